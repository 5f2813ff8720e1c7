# An example scheduled workflow (GitHub Actions) for a 2-core runner: every night,
# scripts/nightly.sh on a manifest, the nights kept between runs in the runner's cache (the
# throughput history, OUT/throughput.jsonl, and the rates plot grow with them), the summary
# uploaded, the job failing when a `diff --fail-on` threshold is exceeded (exit status 5).
# Copy it to .github/workflows/nightly.yml to use it. Not run by .ci/run, and not yet run on
# GitHub. The manifest is the category-wide one (datasets/nightly.toml: 600 transfers onto the
# 210 instances of datasets/wide.toml, regenerated each night in two seconds).
name: nightly
on:
  schedule:
    - cron: "0 2 * * *"
  workflow_dispatch:
jobs:
  nightly:
    runs-on: ubuntu-latest
    timeout-minutes: 300
    env:
      MANIFEST: datasets/nightly.toml
      NIGHTLY_FAIL_ON: "functional-drop=2 sim-pass-drop=2 missing=0 slowdown=1.5"
      NIGHTLY_THREADS: "2"
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - name: The nights kept so far
        uses: actions/cache/restore@v4
        with:
          path: nights
          key: nights-${{ github.run_id }}
          restore-keys: nights-
      - name: Build
        run: |
          source scripts/setup.sh
          cargo build --release --locked
          wait_for_python
      - name: The category-wide objects (deterministic, the same files every night)
        run: ./target/release/warpgrasp dataset generate --manifest datasets/wide.toml --out datasets/wide -q
      - name: Tonight
        run: bash scripts/nightly.sh "$MANIFEST" nights
      - name: Keep 90 nights, and of them only the last one's database (the next diff's OLD)
        if: always()
        run: |
          ls -d nights/*/ 2>/dev/null | head -n -90 | xargs -r rm -rf
          ls -d nights/*/ 2>/dev/null | head -n -1 | while read -r night; do
            rm -rf "$night/db"
          done
      - uses: actions/cache/save@v4
        if: always()
        with:
          path: nights
          key: nights-${{ github.run_id }}
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: nightly-summary
          path: |
            nights/*/summary.md
            nights/*/diff.txt
            nights/rates.png
            nights/throughput.jsonl
