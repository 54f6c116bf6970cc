//! `cuff`: the command-line front end. It owns files, units shown to people, pictures and exit
//! codes; the physics lives in the library crates.
//!
//! Exit codes: 0 success; 1 the solve ran but did not converge (outputs say why); 2 bad input
//! (nothing written); 3 an output could not be written.

mod common;
mod optimise;
mod population;
mod recording;
mod report;
mod run;
mod studio;
mod verify;
mod view3d;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "cuff",
    version,
    about = "Exoskeleton and orthosis cuff design: secure a limb into its cuffs and see the pressure it feels"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Secure a limb into a scene's cuffs: pressure maps, CoP, strap loads (summary.json, CSV, PNG)
    Run(run::RunArgs),
    /// Thesis pressure-map metrics of a Tekscan ASCII export (.asf/.csv), with a picture over time
    Metrics(recording::metrics::MetricsArgs),
    /// A scene's sensor (simulated) against a Tekscan recording: force, active area, CoP differences
    Compare(recording::compare::CompareArgs),
    /// One indentation experiment (IndentCase RON): force, peak pressure, contact size, profile
    Indent(verify::indent::IndentArgs),
    /// The model ladder against Hertz, the thesis' Table 8.1 case and the finite-element cases
    Validate(verify::validate::ValidateArgs),
    /// Search a design space for the best cuff: best.ron, before/after pictures, spring curves, STL
    Optimise(optimise::OptimiseArgs),
    /// Evaluate a grid or Latin-hypercube sample of a design space (shardable) into a CSV
    Sweep(optimise::sweep::SweepArgs),
    /// One design on every limb of a population (shardable): share fitted, percentiles, worst served
    Population(population::PopulationArgs),
    /// Merge sweep shards (CSV files) or population shards (folders) into the unsharded output
    Merge(population::merge::MergeArgs),
    /// Speed against accuracy: every model and resolution timed against its reference
    Bench(verify::bench::BenchArgs),
    /// The design in the browser: change a cuff or strap and see the pressure again (127.0.0.1)
    Studio(studio::StudioArgs),
}

/// Why a command failed, which decides its exit code.
#[derive(Debug)]
pub enum Failure {
    /// The user's input is wrong (exit 2, nothing written).
    Input(String),
    /// An output could not be written (exit 3).
    Output(anyhow::Error),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => run::run(a),
        Command::Metrics(a) => recording::metrics::run(a),
        Command::Compare(a) => recording::compare::run(a),
        Command::Indent(a) => verify::indent::run(a),
        Command::Validate(a) => verify::validate::run(a),
        Command::Optimise(a) => optimise::run(a),
        Command::Sweep(a) => optimise::sweep::run(a),
        Command::Population(a) => population::run_cmd(a),
        Command::Merge(a) => population::merge::run(a),
        Command::Bench(a) => verify::bench::run_cmd(a),
        Command::Studio(a) => studio::run(a),
    };
    let code = match result {
        Ok(code) => code,
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            2
        }
        Err(Failure::Output(e)) => {
            eprintln!("error: {e:#}");
            3
        }
    };
    std::process::exit(code);
}
