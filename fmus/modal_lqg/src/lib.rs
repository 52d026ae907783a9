//! ModalLQG.fmu: the model lives in `rijke::fmu::controller`, the FMI layer in `rijke-fmi2`.
#![allow(non_snake_case)]

rijke_fmi2::export_fmi2!(rijke::fmu::controller::ModalLqg);
