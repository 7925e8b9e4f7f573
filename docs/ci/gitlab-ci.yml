# texstage render checks in GitLab CI: copy into .gitlab-ci.yml. Installs
# lavapipe, runs every check in two shards, keeps the report as an
# artifact and the JUnit file as the merge request's test report.
render-checks:
  image: rust:1-bookworm
  parallel: 2
  before_script:
    - apt-get update && apt-get install -y mesa-vulkan-drivers libvulkan1 vulkan-validationlayers
    - cargo install --locked --git https://example.invalid/texstage.git texstage
  script:
    - export VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
    - texstage check ci/checks.toml --shard "${CI_NODE_INDEX}/${CI_NODE_TOTAL}" --junit out/check/junit.xml
  artifacts:
    when: always
    paths:
      - out/check/
    reports:
      junit: out/check/junit.xml
