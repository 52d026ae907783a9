//! `rijke`: the command-line front end. It only parses the arguments and dispatches to the
//! subcommands of `rijke::commands`.

use clap::{Parser, Subcommand};
use rijke::commands::{
    cosim, design, eig, export_ss, freqresp, package, sample, simulate, ExitCode,
};

#[derive(Parser)]
#[command(
    name = "rijke",
    version,
    about = "Annular Rijke tube: network model, modal LQG control, FMI 2.0 and 3.0 FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The paper's closed-loop runs through the master and the FMUs: Fig. 13 (Sect. 6.1) and
    /// the experiment of Figs. 14-15 (Sect. 6.2). What `cargo run --release` does.
    Simulate(simulate::SimulateArgs),
    /// Build the FMU binaries (cargo, release profile) and write AnnularRijke.fmu and
    /// ModalLQG.fmu for FMI 2.0 and 3.0.
    Package(package::PackageArgs),
    /// All eigenvalues of the complete model, with the half-wave family of Fig. 12.
    Eig(eig::EigArgs),
    /// Write the complete linear model (A, B, C, D, signal names) as JSON.
    ExportSs(export_ss::ExportSsArgs),
    /// Magnitude and phase of one input-output pair (the paper's Fig. 7).
    Freqresp(freqresp::FreqrespArgs),
    /// Modal LQG design (paper Sect. 4): three sampled controllers, written as JSON.
    Design(design::DesignArgs),
    /// Co-simulate FMI 2.0 / 3.0 Co-Simulation FMUs: fixed communication step, Jacobi
    /// exchange, results as CSV.
    Cosim(cosim::CosimArgs),
    /// One sample of a Monte-Carlo study: a rig with per-tube deviations (JSON spec), its
    /// eigenvalues near the unstable modes, open-loop cycle and closed loop; one JSON row.
    Sample(sample::SampleArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        None => simulate::run(&Cli::parse_from(["rijke", "simulate"]).simulate_args()),
        Some(Command::Simulate(a)) => simulate::run(&a),
        Some(Command::Package(a)) => package::run(&a),
        Some(Command::Eig(a)) => eig::run(&a),
        Some(Command::ExportSs(a)) => export_ss::run(&a),
        Some(Command::Freqresp(a)) => freqresp::run(&a),
        Some(Command::Design(a)) => design::run(&a),
        Some(Command::Cosim(a)) => cosim::run(&a),
        Some(Command::Sample(a)) => sample::run(&a),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(e.downcast_ref::<ExitCode>().map_or(1, |c| c.code));
    }
}

impl Cli {
    /// The arguments of `rijke simulate` with its defaults.
    fn simulate_args(self) -> simulate::SimulateArgs {
        match self.command {
            Some(Command::Simulate(a)) => a,
            _ => unreachable!("parsed from [\"rijke\", \"simulate\"]"),
        }
    }
}
