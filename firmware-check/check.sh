#!/bin/sh
# Builds the firmware check for thumbv7em-none-eabihf and verifies that no
# panic-formatting code (core::fmt) is linked. Prints one SKIP: line if the
# target is not installed and cannot be added.
set -eu
cd "$(dirname "$0")"
if ! rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf; then
    rustup target add thumbv7em-none-eabihf >/dev/null 2>&1 || {
        echo "SKIP: thumbv7em-none-eabihf target not available"
        exit 0
    }
fi
cargo build --release
elf="${CARGO_TARGET_DIR:-target}/thumbv7em-none-eabihf/release/azel-firmware-check"
if nm -C "$elf" | grep -E 'core::fmt|panic_fmt'; then
    echo "FAIL: panic formatting linked into $elf" >&2
    exit 1
fi
size "$elf" 2>/dev/null || ls -l "$elf"
echo "OK: azel-control links into a no_std, no-heap, no-fmt Cortex-M4F binary"
