#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Install every Debian package that building and testing libepipolar needs.
# Idempotent; run as root (or with sudo) on Debian 12.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PKGS=(
  build-essential cmake pkg-config         
  liblapacke-dev liblapack-dev             
  libgfortran-12-dev                       
  check                                    
  python3 python3-venv python3-dev         
  swig default-jdk-headless                
  clang-format                             
  clang libclang-rt-14-dev llvm            
  abigail-tools                            
  gcovr                                    
  librsvg2-bin                             
  libsqlite3-dev                           
)
missing=()
for p in "${PKGS[@]}"; do
  case "$p" in \#*) continue ;; esac
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
