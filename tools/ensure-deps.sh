#!/usr/bin/env bash
# Installs what sepao needs to build and run, where it is missing (Debian/Ubuntu, via apt-get):
#   - the Vulkan loader, Mesa's CPU driver lavapipe, the Khronos validation layer, vulkaninfo;
#   - cmake, ninja, python3 and a C++ compiler, which the shaderc crate builds glslang with;
#   - for `sepao view`: the X11 client libraries winit opens (libX11, libXcursor, libXrandr,
#     libXi, libxkbcommon-x11) and Xvfb, the X server its tests start on displays of their own.
# Safe to run again: it does nothing when everything is there.
set -euo pipefail

packages=(libvulkan1 mesa-vulkan-drivers vulkan-validationlayers vulkan-tools cmake ninja-build python3 g++
  libx11-6 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon-x11-0 xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "ensure-deps: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null 2>&1; then
  echo "ensure-deps: cargo is missing; install a Rust toolchain (1.85 or newer) first, e.g. with rustup" >&2
  exit 1
fi
