//! FMI 2.0 Co-Simulation export layer (in progress)
