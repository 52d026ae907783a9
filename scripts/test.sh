#!/usr/bin/env bash
# The project's test command: formatting, lints, the Rust test suite (which also drives
# the fmpy checks through the virtual environment made here).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
export RIJKE_PYTHON="$(bash scripts/python-env.sh | tail -n 1)"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
# The docs' links resolve (private items too: the model's docs are mostly for its developers).
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --document-private-items --quiet
cargo test --workspace --release
