//! `cuff`: the command-line front end. It owns files, units shown to people, pictures and exit
//! codes; the physics lives in the library crates.
//!
//! Exit codes: 0 success; 1 the solve ran but did not converge (outputs say why); 2 bad input
//! (nothing written); 3 an output could not be written.

mod best_scene;
mod cmd_bench;
mod cmd_compare;
mod cmd_indent;
mod cmd_merge;
mod cmd_metrics;
mod cmd_optimise;
mod cmd_population;
mod cmd_run;
mod cmd_sweep;
mod cmd_validate;
mod curves;
mod gait_laws;
mod gait_out;
mod gait_plot;
mod limits_out;
mod output;
mod plot;
mod population_out;
mod population_plot;
mod report;
mod scan;
mod sensors;
mod standoff_plot;
mod status;
mod studio;
mod summary;
mod summary_text;
mod threads;
mod tissue_plot;
mod units;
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
    Run(cmd_run::RunArgs),
    /// Thesis pressure-map metrics of a Tekscan ASCII export (.asf/.csv), with a picture over time
    Metrics(cmd_metrics::MetricsArgs),
    /// A scene's sensor (simulated) against a Tekscan recording: force, active area, CoP differences
    Compare(cmd_compare::CompareArgs),
    /// One indentation experiment (IndentCase RON): force, peak pressure, contact size, profile
    Indent(cmd_indent::IndentArgs),
    /// The model ladder against Hertz, the thesis' Table 8.1 case and the finite-element cases
    Validate(cmd_validate::ValidateArgs),
    /// Search a design space for the best cuff: best.ron, before/after pictures, spring curves, STL
    Optimise(cmd_optimise::OptimiseArgs),
    /// Evaluate a grid or Latin-hypercube sample of a design space (shardable) into a CSV
    Sweep(cmd_sweep::SweepArgs),
    /// One design on every limb of a population (shardable): share fitted, percentiles, worst served
    Population(cmd_population::PopulationArgs),
    /// Merge sweep shards (CSV files) or population shards (folders) into the unsharded output
    Merge(cmd_merge::MergeArgs),
    /// Speed against accuracy: every model and resolution timed against its reference
    Bench(cmd_bench::BenchArgs),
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
        Command::Run(a) => cmd_run::run(a),
        Command::Metrics(a) => cmd_metrics::run(a),
        Command::Compare(a) => cmd_compare::run(a),
        Command::Indent(a) => cmd_indent::run(a),
        Command::Validate(a) => cmd_validate::run(a),
        Command::Optimise(a) => cmd_optimise::run(a),
        Command::Sweep(a) => cmd_sweep::run(a),
        Command::Population(a) => cmd_population::run_cmd(a),
        Command::Merge(a) => cmd_merge::run(a),
        Command::Bench(a) => cmd_bench::run_cmd(a),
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
