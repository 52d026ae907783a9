//! AnnularRijke.fmu (FMI 2.0 and 3.0 from one binary): the model lives in
//! `rijke_fmu_models::plant`, the FMI faces in `rijke-fmi-export`.
#![allow(non_snake_case)]

rijke_fmi_export::export_fmi2!(rijke_fmu_models::plant::AnnularRijke);
rijke_fmi_export::export_fmi3!(rijke_fmu_models::plant::AnnularRijke);
