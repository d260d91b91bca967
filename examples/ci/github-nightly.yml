# The nightly on GitHub Actions: the scenario library split across a matrix of 3 runners by GoogleTest's sharding
# variables, then one job merging the shards into one JUnit report and index page and keeping the night in a history
# cache (docs/nightly.md). Copy it to .github/workflows/nightly.yml; the matrix sets the number of shards.
name: nightly
on:
  schedule: [{cron: "0 2 * * *"}]
  workflow_dispatch:
jobs:
  nightly:
    runs-on: ubuntu-latest
    container: debian:12
    timeout-minutes: 30
    strategy:
      fail-fast: false
      matrix: {shard: [0, 1, 2]}
    env: {GTEST_TOTAL_SHARDS: 3, GTEST_SHARD_INDEX: "${{ matrix.shard }}"}
    steps:
      - uses: actions/checkout@v4
      - run: ci/nightly --out out/shard-${{ matrix.shard }}
      - uses: actions/upload-artifact@v4
        if: always()
        with: {name: "nightly-shard-${{ matrix.shard }}", path: "out/shard-${{ matrix.shard }}"}
  merge:
    needs: nightly
    if: always()
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with: {pattern: nightly-shard-*, path: out}
      - uses: actions/cache/restore@v4
        with: {path: history, key: "pta-history-${{ github.run_id }}", restore-keys: pta-history-}
      - run: ci/nightly --merge out/nightly-shard-* --out out/nightly --history history
      - uses: actions/cache/save@v4
        if: always()
        with: {path: history, key: "pta-history-${{ github.run_id }}"}
      - uses: actions/upload-artifact@v4
        if: always()
        with: {name: nightly, path: out/nightly}
      - uses: mikepenz/action-junit-report@v4  # failures and errors as annotations, skipped listed
        if: always()
        with: {report_paths: out/nightly/junit.xml, include_passed: true}
