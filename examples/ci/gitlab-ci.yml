# The nightly on GitLab CI (a pipeline schedule): the scenario library split across 3 runners by GoogleTest's
# sharding variables, then one job merging the shards into one JUnit report and index page and keeping the night in
# a history cache (docs/nightly.md). Copy it to .gitlab-ci.yml; `parallel` sets the number of shards.
stages: [nightly, merge]

nightly:
  stage: nightly
  image: debian:12
  rules:
    - if: $CI_PIPELINE_SOURCE == "schedule"
  parallel: 3
  timeout: 30 minutes
  script:
    - export GTEST_TOTAL_SHARDS=$CI_NODE_TOTAL GTEST_SHARD_INDEX=$((CI_NODE_INDEX - 1))
    - ci/nightly --out out/shard-$GTEST_SHARD_INDEX
  artifacts:
    when: always
    paths: [out/]

merge:
  stage: merge
  image: debian:12
  rules:
    - if: $CI_PIPELINE_SOURCE == "schedule"
      when: always
  needs: [nightly]
  script:
    - ci/nightly --merge out/shard-* --out out/nightly --history history
  cache:
    key: pta-nightly-history-$CI_COMMIT_REF_SLUG
    paths: [history/]
    when: always
  artifacts:
    when: always
    paths: [out/]
    reports:
      junit: out/nightly/junit.xml
