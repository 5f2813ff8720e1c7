//! Contact variants: combinations of the contacts' alternatives, best first.

use std::collections::{BinaryHeap, HashSet};

use serde::Serialize;

use super::warped::WarpedContact;

/// One choice of alternative per contact.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variant {
    /// For each contact, the index of its chosen alternative.
    pub choices: Vec<usize>,
    /// The sum of the chosen alternatives' D.
    pub total_distance: f64,
}

/// Up to `limit` variants in order of total D (ties by the choices, lexicographically), found
/// best-first without enumerating every combination. Contacts without alternatives are skipped
/// (their choice is 0).
pub(super) fn best_variants(contacts: &[WarpedContact], limit: usize) -> Vec<Variant> {
    // Each contact's alternatives by D.
    let sorted: Vec<Vec<usize>> = contacts
        .iter()
        .map(|c| {
            let mut order: Vec<usize> = (0..c.alternatives.len()).collect();
            order.sort_by(|&a, &b| {
                c.alternatives[a].distance.total_cmp(&c.alternatives[b].distance).then(a.cmp(&b))
            });
            order
        })
        .collect();
    let total = |ranks: &[usize]| -> f64 {
        ranks
            .iter()
            .enumerate()
            .map(|(c, &r)| sorted[c].get(r).map_or(0.0, |&a| contacts[c].alternatives[a].distance))
            .sum()
    };
    #[derive(PartialEq)]
    struct Entry(f64, Vec<usize>);
    impl Eq for Entry {}
    impl PartialOrd for Entry {
        fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl Ord for Entry {
        fn cmp(&self, other: &Self) -> std::cmp::Ordering {
            other.0.total_cmp(&self.0).then_with(|| other.1.cmp(&self.1)) // min-heap
        }
    }
    let start = vec![0; contacts.len()];
    let mut heap = BinaryHeap::from([Entry(total(&start), start.clone())]);
    let mut seen = HashSet::from([start]);
    let mut variants = Vec::new();
    while let Some(Entry(distance, ranks)) = heap.pop() {
        let choices = ranks
            .iter()
            .enumerate()
            .map(|(c, &r)| sorted[c].get(r).copied().unwrap_or(0))
            .collect();
        variants.push(Variant { choices, total_distance: distance });
        if variants.len() >= limit {
            break;
        }
        for c in 0..ranks.len() {
            if ranks[c] + 1 < sorted[c].len() {
                let mut next = ranks.clone();
                next[c] += 1;
                if seen.insert(next.clone()) {
                    heap.push(Entry(total(&next), next));
                }
            }
        }
    }
    variants
}
