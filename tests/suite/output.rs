//! The Parquet writer, read back with parquet's own Arrow reader.

use std::fs::File;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt32Type};
use arrow_array::{Array, DictionaryArray};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, UnitVector3, Vector3};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use warpgrasp::output::{
    CandidateRow, CandidateWriter, RowIds, TransferKey, TransferPair, write_candidates,
};
use warpgrasp::replan::{Candidate, CandidateContact, Stage, Status};

fn row(sample: usize, fc: bool) -> CandidateRow {
    let pose = Isometry3::from_parts(
        Translation3::new(0.1, 0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    );
    let contacts = (0..sample % 3)
        .map(|k| CandidateContact {
            link: k,
            point: Point3::new(k as f64, 1.0, 2.0),
            normal: UnitVector3::new_normalize(Vector3::new(0.0, 0.0, 1.0)),
        })
        .collect::<Vec<_>>();
    CandidateRow {
        ids: RowIds {
            key: TransferKey {
                pair: TransferPair {
                    category: "mug".into(),
                    source_object: "mug_00".into(),
                    source_grasp: "handle".into(),
                    target_object: format!("mug_0{}", 1 + sample % 2),
                },
                method: warpgrasp::replan::Method::Warped,
            },
            variant: 3,
        },
        contact_links: contacts.iter().map(|c| format!("link{}", c.link)).collect(),
        candidate: Candidate {
            stage: if sample == 0 { Stage::Feasibility } else { Stage::Sampling },
            sample,
            approached: sample % 3 == 2,
            approach_distance: (sample % 3 == 2).then_some(0.004),
            pose,
            q: vec![0.1 * sample as f64; 4],
            contacts,
            fc,
            epsilon: fc.then_some(0.05),
            volume: None,
            f_c: 1.5,
            f_g: f64::INFINITY,
            self_penetration: Some(0.0),
            removal_translation: 0.01,
            removal_rotation: 0.02,
            status: if fc { Status::Ok } else { Status::NotFc },
            time_us: 1234,
        },
        message: (!fc).then(|| "not force closure".to_string()),
        selected: sample == 1,
        overlap: 0.9,
        warp_distance: Some(2.5),
        source_epsilon: None,
        truth: Default::default(),
        validation: None,
        fixed_load_pass: None,
        warped: Vec::new(),
    }
}

#[test]
fn rows_read_back_with_their_values_types_and_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("part.parquet");
    let rows: Vec<_> = (0..7).map(|i| row(i, i % 2 == 1)).collect();
    let metadata = vec![("seed".to_string(), "42".to_string())];
    assert_eq!(write_candidates(&path, &rows, &metadata).unwrap(), 7);
    assert!(!warpgrasp::io::partial_path(&path).exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left");
    let builder = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).unwrap()).unwrap();
    let kv = builder.metadata().file_metadata().key_value_metadata().unwrap();
    assert!(kv.iter().any(|k| k.key == "seed" && k.value.as_deref() == Some("42")));
    let batches: Vec<_> = builder.build().unwrap().map(|b| b.unwrap()).collect();
    let batch = arrow_select_concat(&batches);
    assert_eq!(batch.num_rows(), 7);
    let strings = |name: &str| -> Vec<String> {
        let column = batch.column_by_name(name).unwrap();
        let dict: &DictionaryArray<arrow_array::types::Int32Type> = column.as_dictionary();
        let values = dict.values().as_string::<i32>();
        dict.keys().iter().map(|k| values.value(k.unwrap() as usize).to_string()).collect()
    };
    assert_eq!(
        strings("target_object"),
        rows.iter().map(|r| r.ids.key.pair.target_object.clone()).collect::<Vec<_>>()
    );
    assert_eq!(strings("status")[..2], ["not_fc".to_string(), "ok".to_string()]);
    assert_eq!(strings("stage")[0], "feasibility");
    let samples = batch.column_by_name("sample").unwrap().as_primitive::<UInt32Type>();
    assert_eq!(samples.values().to_vec(), (0..7).collect::<Vec<u32>>());
    let epsilon = batch.column_by_name("epsilon").unwrap().as_primitive::<Float64Type>();
    assert!(epsilon.is_null(0) && (epsilon.value(1) - 0.05).abs() < 1e-15);
    // An infinite f_g (no contacts to score) is stored as null, not inf.
    assert!(batch.column_by_name("f_g").unwrap().is_null(0));
    let pose = batch.column_by_name("hand_pose").unwrap().as_fixed_size_list();
    let first = pose.value(0);
    let first = first.as_primitive::<Float64Type>();
    let q = rows[0].candidate.pose.rotation.quaternion();
    assert_eq!(first.values().to_vec(), vec![0.1, 0.2, 0.3, q.w, q.i, q.j, q.k]);
    let points = batch.column_by_name("contact_points").unwrap().as_list::<i32>();
    assert_eq!(points.value(2).len(), 2);
    let selected = batch.column_by_name("selected").unwrap().as_boolean();
    assert_eq!(selected.true_count(), 1);
    let message = batch.column_by_name("message").unwrap().as_string::<i32>();
    assert_eq!(message.value(0), "not force closure");
    assert!(message.is_null(1));
}

#[test]
fn an_unfinished_file_never_appears_under_its_name() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("part.parquet");
    let mut writer = CandidateWriter::create(&path, &[]).unwrap();
    writer.write(&[row(0, true)]).unwrap();
    assert!(!path.exists());
    drop(writer);
    assert!(!path.exists(), "a writer dropped without finish leaves no file under the name");
}

/// `read_rows` gives back what the writer wrote, column by column as the schema stores it:
/// the key, ids, outcome, pose, joints, contacts, warped contacts and truth columns, with an
/// infinite f_g as null and no validation as a null `sim_pass`.
#[test]
fn rows_read_back_as_stored_rows_equal_the_rows_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("part.parquet");
    let mut rows: Vec<_> = (0..5).map(|i| row(i, i % 2 == 1)).collect();
    rows[1].truth.functional = Some(true);
    rows[1].truth.keys_ok = Some(false);
    rows[1].truth.judge_errors = vec![Some(0.004), None];
    rows[1].truth.judge_weights = vec![2.0, 1.0];
    rows[1].truth.align_error = Some(0.003);
    rows[1].source_epsilon = Some(0.07);
    rows[2].candidate.f_g = 0.25;
    rows[2].fixed_load_pass = Some(false);
    rows[4].fixed_load_pass = Some(true);
    rows[3].warped = vec![(
        "link1".into(),
        Point3::new(0.1, 0.2, 0.3),
        UnitVector3::new_normalize(Vector3::x()),
    )];
    write_candidates(&path, &rows, &[]).unwrap();
    let stored = warpgrasp::output::read_rows(&path).unwrap();
    assert_eq!(stored.len(), rows.len());
    let triple = |p: &Point3<f64>| [p.x, p.y, p.z];
    for (written, read) in rows.iter().zip(&stored) {
        let c = &written.candidate;
        assert_eq!(read.key, written.ids.key);
        assert_eq!((read.variant, read.stage, read.sample as usize), (3, c.stage, c.sample));
        assert_eq!(
            (read.status, &read.message, read.selected),
            (c.status, &written.message, written.selected)
        );
        assert_eq!((read.epsilon, read.f_g), (c.epsilon, Some(c.f_g).filter(|f| f.is_finite())));
        assert_eq!(read.source_epsilon, written.source_epsilon);
        let truth = &written.truth;
        assert_eq!((read.functional, read.keys_ok), (truth.functional, truth.keys_ok));
        assert_eq!(
            (&read.judge_errors, &read.judge_weights),
            (&truth.judge_errors, &truth.judge_weights)
        );
        assert_eq!((read.align_error, read.warp_error), (truth.align_error, truth.warp_error));
        assert_eq!((read.time_us, read.sim_pass), (1234, None));
        assert_eq!(read.sim_pass_fixed, written.fixed_load_pass);
        assert!((read.pose().inverse() * c.pose).translation.vector.norm() < 1e-12);
        assert_eq!(read.joints, c.q);
        assert_eq!(read.contact_links, written.contact_links);
        let points: Vec<_> = c.contacts.iter().map(|k| triple(&k.point)).collect();
        assert_eq!(read.contact_points, points);
        let normals: Vec<_> =
            c.contacts.iter().map(|k| [k.normal.x, k.normal.y, k.normal.z]).collect();
        assert_eq!(read.contact_normals, normals);
        let links: Vec<_> = written.warped.iter().map(|w| w.0.clone()).collect();
        assert_eq!(read.warped_links, links);
        let points: Vec<_> = written.warped.iter().map(|w| triple(&w.1)).collect();
        assert_eq!(read.warped_points, points);
        let normals: Vec<_> = written.warped.iter().map(|w| [w.2.x, w.2.y, w.2.z]).collect();
        assert_eq!(read.warped_normals, normals);
    }
}

fn arrow_select_concat(batches: &[arrow_array::RecordBatch]) -> arrow_array::RecordBatch {
    assert_eq!(batches.len(), 1, "one batch was written");
    batches[0].clone()
}

/// The README's schema table is the one the code defines ([`warpgrasp::output::COLUMNS`]), and
/// the writer writes exactly those columns, in that order, with those types.
#[test]
fn the_readme_schema_table_is_the_written_schema() {
    let readme = std::fs::read_to_string(crate::common::repo("README.md")).unwrap();
    let start = readme.find("| column | type | meaning |").expect("the README has the table");
    let end = readme[start..].find("\n\n").map_or(readme.len(), |e| start + e + 1);
    let expected = warpgrasp::output::schema_markdown();
    assert!(
        readme[start..end] == expected,
        "README.md's schema table differs from the code's; replace it with:\n{expected}"
    );
    let schema = warpgrasp::output::candidate_schema();
    let names: Vec<&str> = schema.fields().iter().map(|f| f.name().as_str()).collect();
    let defined: Vec<&str> = warpgrasp::output::COLUMNS.iter().map(|c| c.name).collect();
    assert_eq!(names, defined);
}

/// A database written before the columns `approached` and `sim_pass_fixed` existed (the file
/// rewritten without them) reads back with no approach and no fixed-load verdict; one without a
/// column every version wrote is refused, naming it.
#[test]
fn a_database_of_an_earlier_version_reads_without_the_columns_added_since() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("part.parquet");
    let mut rows: Vec<_> = (0..3).map(|i| row(i, true)).collect();
    rows[1].fixed_load_pass = Some(true);
    write_candidates(&path, &rows, &[]).unwrap();
    let without = |dropped: &[&str], name: &str| {
        let reader = ParquetRecordBatchReaderBuilder::try_new(File::open(&path).unwrap())
            .unwrap()
            .build()
            .unwrap();
        let batches: Vec<_> = reader.map(|b| b.unwrap()).collect();
        let batch = arrow_select_concat(&batches);
        let keep: Vec<usize> = (0..batch.num_columns())
            .filter(|&i| !dropped.contains(&batch.schema().field(i).name().as_str()))
            .collect();
        let batch = batch.project(&keep).unwrap();
        let old = dir.path().join(name);
        let mut writer =
            parquet::arrow::ArrowWriter::try_new(File::create(&old).unwrap(), batch.schema(), None)
                .unwrap();
        writer.write(&batch).unwrap();
        writer.close().unwrap();
        old
    };
    let old = without(&["approached", "sim_pass_fixed"], "old.parquet");
    let read = warpgrasp::output::read_rows(&old).unwrap();
    assert_eq!(read.len(), 3);
    assert!(read.iter().all(|r| !r.approached && r.sim_pass_fixed.is_none()));
    let current = warpgrasp::output::read_rows(&path).unwrap();
    assert_eq!(current[1].sim_pass_fixed, Some(true));
    let broken = without(&["fc"], "broken.parquet");
    let error = warpgrasp::output::read_rows(&broken).unwrap_err().to_string();
    assert!(error.contains("\"fc\"") && error.contains("broken.parquet"), "{error}");
}
