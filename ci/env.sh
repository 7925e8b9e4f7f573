#!/usr/bin/env bash
# Shared by ci/demo and ci/test: install what is missing (only when it is
# missing, saying what), then pin the Vulkan loader to lavapipe.
set -euo pipefail

# Debian packages the build and the tests need, by the file that proves each is present.
#   libvulkan1              the Vulkan loader (libvulkan.so.1), loaded at run time by ash
#   mesa-vulkan-drivers     lavapipe, the CPU Vulkan driver
#   vulkan-validationlayers VK_LAYER_KHRONOS_validation (every GPU test runs with it)
#   spirv-tools             spirv-val (every generated shader is validated)
#   g++                     builds glslang (C++) for the glslang crate
#   xvfb                    Xvfb, the X server `texstage view`'s tests open windows on (and xvfb-run)
#   libxkbcommon-x11-0 libxcursor1 libxi6 libxrandr2
#                           what winit's X11 backend loads at run time (`texstage view`)
texstage_require_packages() {
    local missing=()
    dpkg -s libvulkan1 >/dev/null 2>&1 || missing+=(libvulkan1)
    dpkg -s mesa-vulkan-drivers >/dev/null 2>&1 || missing+=(mesa-vulkan-drivers)
    dpkg -s vulkan-validationlayers >/dev/null 2>&1 || missing+=(vulkan-validationlayers)
    command -v spirv-val >/dev/null 2>&1 || missing+=(spirv-tools)
    command -v g++ >/dev/null 2>&1 || missing+=(g++)
    command -v Xvfb >/dev/null 2>&1 || missing+=(xvfb)
    local lib
    for lib in libxkbcommon-x11-0 libxcursor1 libxi6 libxrandr2; do
        dpkg -s "$lib" >/dev/null 2>&1 || missing+=("$lib")
    done
    if [ ${#missing[@]} -eq 0 ]; then
        return 0
    fi
    echo "texstage: installing missing packages: ${missing[*]}" >&2
    if [ "$(id -u)" -ne 0 ]; then
        if command -v sudo >/dev/null 2>&1; then
            sudo apt-get update -q && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
            return
        fi
        echo "texstage: not root and no sudo; run as root: apt-get install ${missing[*]}" >&2
        exit 1
    fi
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
}

texstage_require_cargo() {
    if ! command -v cargo >/dev/null 2>&1; then
        if [ -x "$HOME/.cargo/bin/cargo" ]; then
            export PATH="$HOME/.cargo/bin:$PATH"
        else
            echo "texstage: cargo not found; install Rust (https://rustup.rs) and retry" >&2
            exit 1
        fi
    fi
}

# Pin the loader to lavapipe so results do not depend on the machine's GPU.
# Set TEXSTAGE_ANY_DEVICE=1 to let the loader offer every installed driver.
texstage_pin_lavapipe() {
    if [ -z "${TEXSTAGE_ANY_DEVICE:-}" ]; then
        local icd
        icd=$(ls /usr/share/vulkan/icd.d/lvp_icd.*.json 2>/dev/null | head -n 1 || true)
        if [ -n "$icd" ]; then
            export VK_DRIVER_FILES="$icd"
            export VK_ICD_FILENAMES="$icd"
        fi
    fi
}

texstage_require_packages
texstage_require_cargo
texstage_pin_lavapipe
