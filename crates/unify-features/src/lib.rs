//! Intentionally empty: this crate only exists for its dependency features (see Cargo.toml).
