# texstage render checks in GitHub Actions: copy to .github/workflows/ of a
# repository that keeps stage setups under scenes/ and a manifest in
# ci/checks.toml. Installs lavapipe (Mesa's software Vulkan driver), runs
# every check and keeps the report (images, HTML, JUnit) as an artifact.
name: render-checks
on: [push, pull_request]
jobs:
  check:
    runs-on: ubuntu-24.04
    strategy:
      matrix:
        shard: ["1/2", "2/2"]
    steps:
      - uses: actions/checkout@v4
      - name: Install lavapipe and the Vulkan loader
        run: sudo apt-get update && sudo apt-get install -y mesa-vulkan-drivers libvulkan1 vulkan-validationlayers
      - name: Install texstage
        run: cargo install --locked --git https://example.invalid/texstage.git texstage
      - name: Render checks
        env:
          VK_ICD_FILENAMES: /usr/share/vulkan/icd.d/lvp_icd.x86_64.json
        run: texstage check ci/checks.toml --shard ${{ matrix.shard }} --junit out/check/junit.xml --json out/check/results.json
      - name: Keep the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: render-checks-${{ strategy.job-index }}
          path: out/check/
