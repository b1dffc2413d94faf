//! `fullcar frf`: steady-state frequency responses, and the steady state against speed.

use std::io::Write;
use std::path::PathBuf;

use crate::output::{
    Figure, OutputFiles, frf_figure, save_figure, speed_response_figure, write_figure_csv,
};
use clap::Args;
use fullcar::analysis::{
    Derivative, Outputs, Response, RoadInput, RunLength, SweepBase, frequency_response,
    log_frequencies, range, steady_state_against_speed, sweep,
};
use fullcar::numerics::Method;
use fullcar::road::RoadSpec;

use super::{ModelArgs, RunArgs};

pub const EXAMPLES: &str = "Examples:
  fullcar frf --response r_dz_ddot --plot seat             # seat acceleration per metre of road, wheel 1
  fullcar frf --response theta_cx --input paper-road --speed 10 --out roll.csv
  fullcar frf --response r_cz_ddot --input in-phase --freqs 0.5:20 --points 200
  fullcar frf --response r_dz_ddot --speeds 3:50:0.1 --plot seat_speed   # steady state vs the sweep's peaks";

/// The road inputs as clap's possible values, named and explained by the library.
fn input_parser() -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(
        RoadInput::NAMES.map(|(name, help)| clap::builder::PossibleValue::new(name).help(help)),
    )
}

#[derive(Debug, Args)]
pub struct FrfArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    run: RunArgs,
    /// The response, named as in the simulate CSV: r_dz, r_dz_dot, r_dz_ddot, theta_cx, …
    /// (`--output` is the old name).
    #[arg(long, value_name = "NAME", alias = "output")]
    response: String,
    /// Where the road acts.
    #[arg(long, default_value = "r_1", value_parser = input_parser())]
    input: String,
    /// Speed for --input paper-road, m/s.
    #[arg(
        long,
        default_value_t = 20.0,
        value_name = "M_PER_S",
        allow_hyphen_values = true
    )]
    speed: f64,
    /// The band of frequencies, Hz: LO:HI [default: 0.1:30].
    #[arg(long, value_name = "LO:HI", value_parser = freqs_parser, allow_hyphen_values = true)]
    freqs: Option<(f64, f64)>,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 400, value_name = "N", allow_hyphen_values = true, value_parser = frf_points)]
    points: usize,
    /// Instead of a band of frequencies: the steady-state amplitude on the endless paper road
    /// against speed, beside the transient peak of the sweep over the finite road, at these
    /// speeds, m/s: a range FROM:TO:STEP or a list v1,v2,… [default: 3:50:0.1].
    #[arg(
        long,
        value_name = super::SPEEDS,
        value_parser = super::speeds_parser,
        allow_hyphen_values = true,
        conflicts_with_all = ["freqs", "points"]
    )]
    speeds: Option<super::SpeedList>,
    /// --speeds at its default range.
    #[arg(long, conflicts_with_all = ["freqs", "points"])]
    against_speed: bool,
    /// Old spellings: --from/--to were Hz, or m/s with --against-speed; --step its speed step.
    #[arg(long, allow_hyphen_values = true, hide = true)]
    from: Option<f64>,
    #[arg(long, allow_hyphen_values = true, hide = true)]
    to: Option<f64>,
    #[arg(long, allow_hyphen_values = true, hide = true)]
    step: Option<f64>,
    /// Write the data here as CSV (f_hz, magnitude, phase_deg; or speed, steady_amplitude,
    /// transient_peak).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Draw the figure to STEM.png and STEM.svg.
    #[arg(long, value_name = "STEM")]
    plot: Option<PathBuf>,
}

/// `--freqs LO:HI`: two frequencies, 0 < LO < HI, Hz.
fn freqs_parser(text: &str) -> Result<(f64, f64), String> {
    let bad = || format!("a band is LO:HI in Hz with 0 < LO < HI (0.1:30), not `{text}`");
    let (lo, hi) = text.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if lo > 0.0 && hi > lo && hi.is_finite() {
        Ok((lo, hi))
    } else {
        Err(bad())
    }
}

/// `--points`: a whole number, the range itself checked by the library.
fn frf_points(text: &str) -> Result<usize, String> {
    text.trim().parse().map_err(|_| {
        format!(
            "it must be a whole number from 2 to {}",
            fullcar::analysis::MAX_FREQUENCIES
        )
    })
}

/// What `frf` computes: a band of frequencies, or the steady state against speed.
enum Plan {
    Band(f64, f64),
    Speeds(Vec<f64>),
}

/// The plan from the flags, the old `--from/--to/--step` read as they were meant (Hz, or m/s
/// with `--against-speed`), with a note naming the new spelling.
fn plan(args: &FrfArgs) -> anyhow::Result<Plan> {
    let old = args.from.is_some() || args.to.is_some() || args.step.is_some();
    if old && (args.freqs.is_some() || args.speeds.is_some()) {
        return Err(super::Usage(
            "--from/--to/--step are the old spellings of --freqs LO:HI and --speeds FROM:TO:STEP: give the new ones alone".into(),
        )
        .into());
    }
    let against = args.against_speed || args.speeds.is_some() || (old && args.step.is_some());
    if against {
        if let Some(speeds) = &args.speeds {
            return Ok(Plan::Speeds(speeds.0.clone()));
        }
        let (from, to, step) = (
            args.from.unwrap_or(3.0),
            args.to.unwrap_or(50.0),
            args.step.unwrap_or(0.1),
        );
        if old {
            super::note_later(format!(
                "fullcar frf: note: --from/--to/--step against speed are now --speeds {}:{}:{}; the old names still work but will go",
                fullcar::Num(from),
                fullcar::Num(to),
                fullcar::Num(step)
            ));
        }
        return Ok(Plan::Speeds(
            range(from, to, step).map_err(fullcar::Error::from)?,
        ));
    }
    if old {
        let (lo, hi) = (args.from.unwrap_or(0.1), args.to.unwrap_or(30.0));
        super::note_later(format!(
            "fullcar frf: note: --from/--to in Hz are now --freqs {}:{}; the old names still work but will go",
            fullcar::Num(lo),
            fullcar::Num(hi)
        ));
        return Ok(Plan::Band(lo, hi));
    }
    let (lo, hi) = args.freqs.unwrap_or((0.1, 30.0));
    Ok(Plan::Band(lo, hi))
}

pub fn run(args: &FrfArgs) -> anyhow::Result<()> {
    let plan = plan(args)?;
    let mut outputs = OutputFiles::new();
    args.model.declare_inputs(&mut outputs);
    let csv = outputs.add_optional("--out", args.out.as_ref())?;
    let plots = outputs.add_plots("--plot", args.plot.as_ref())?;
    let response = Response::parse(&args.response).map_err(fullcar::Error::from)?;
    // The frequency response is exact and takes no step: --dt and --method set the transient
    // sweep of --against-speed only, --speed the paper's road input only.
    if let Plan::Band(..) = plan {
        let defaults = (0.001, fullcar::numerics::Method::Exact);
        if (args.run.dt, Method::from(args.run.method)) != defaults {
            return Err(super::Usage(
                "--dt and --method set the time-stepped sweep of --against-speed; the frequency response itself is exact and has no step".into(),
            )
            .into());
        }
        if args.speed != 20.0 && !RoadInput::needs_speed(&args.input) {
            return Err(super::Usage(format!(
                "--speed {} is for --input paper-road (the wheels' delays) or --against-speed; the other inputs do not depend on the speed",
                fullcar::Num(args.speed)
            ))
            .into());
        }
    }
    let (car, params, note) = args.model.linear_model("frf", args.run.model.into())?;
    let road = args.run.road(&params)?;
    // The report is held until the files have landed.
    let mut out: Vec<u8> = Vec::new();

    let figure: Figure = match plan {
        Plan::Speeds(speeds) => {
            let steady = steady_state_against_speed(&car, &road, response, &speeds)
                .map_err(fullcar::Error::from)?;
            let base = SweepBase {
                params: params.clone(),
                road: RoadSpec::PaperSine(args.run.sine_settings()?),
                speed: args.speed,
                length: RunLength::Duration(6.25),
                dt: args.run.dt,
                method: args.run.method.into(),
                variant: args.run.model.into(),
                nonlinear: Default::default(),
                comfort: Default::default(),
                // Only the peaks are compared: the weighting filters are not needed.
                outputs: Outputs {
                    peaks: true,
                    velocity_peaks: true,
                    road_holding: true,
                    working_space: true,
                    ..Outputs::none()
                },
            };
            if let Response::Weighted(_) = response {
                return Err(super::Usage(format!(
                "--against-speed compares peaks, and a weighted acceleration's is not one the sweep reports: use {} without --against-speed, or its r.m.s. in `fullcar sweep`",
                response.name()
            ))
            .into());
            }
            let summaries =
                sweep(&base, "speed", &speeds, &|_| {}).map_err(fullcar::Error::from)?;
            let transient: Vec<f64> = summaries
                .iter()
                .map(|s| match response {
                    Response::Coordinate {
                        coordinate,
                        derivative,
                    } => {
                        let i = coordinate.index();
                        match (derivative, s.peaks, s.velocity_peaks) {
                            (Derivative::Displacement, Some(p), _) => p.displacement[i],
                            (Derivative::Velocity, _, Some(v)) => v[i],
                            (Derivative::Acceleration, Some(p), _) => p.acceleration[i],
                            _ => f64::NAN,
                        }
                    }
                    Response::TyreLoad(w) => {
                        s.road_holding.map_or(f64::NAN, |r| r.peak_dynamic_load[w])
                    }
                    Response::Deflection(w) => {
                        s.working_space.map_or(f64::NAN, |ws| ws.deflections[w].0)
                    }
                    Response::Weighted(_) => f64::NAN,
                })
                .collect();
            let largest = |values: &[f64]| {
                values
                    .iter()
                    .zip(&speeds)
                    .fold(
                        (0.0, speeds[0]),
                        |best, (&y, &v)| if y > best.0 { (y, v) } else { best },
                    )
            };
            let (s_max, s_at) = largest(&steady);
            let (t_max, t_at) = largest(&transient);
            writeln!(
                out,
                "fullcar frf: {} against speed ({} speeds), sine road A = {} m, λ = {} m; the linear model, tyres in contact",
                response.name(),
                speeds.len(),
                road.amplitude(),
                road.lambda()
            )?;
            writeln!(
                out,
                "  steady state on an endless sine: largest {s_max:.5e} {} at {s_at} m/s",
                response.unit()
            )?;
            writeln!(
                out,
                "  transient peak over the finite road (6.25 s runs): largest {t_max:.5e} {} at {t_at} m/s",
                response.unit()
            )?;
            speed_response_figure(response, &speeds, &steady, &transient)
        }
        Plan::Band(lo, hi) => {
            let input =
                RoadInput::parse(&args.input, &road, args.speed).map_err(fullcar::Error::from)?;
            let description = match input {
                RoadInput::Delayed(_) => format!("the paper's road pattern at {} m/s", args.speed),
                _ => input.describe(),
            };
            let frequencies = log_frequencies(lo, hi, args.points).map_err(|error| match error {
            // The library names the band's ends as a range's; here they are one flag.
            fullcar::analysis::FrfError::BadRange { .. } => anyhow::Error::from(super::Usage(format!(
                "--freqs {}:{} is not allowed: both must be from 1e-6 to 1e6 Hz, LO below HI",
                fullcar::Num(lo),
                fullcar::Num(hi)
            ))),
            other => fullcar::Error::from(other).into(),
        })?;
            let values: Vec<_> = frequencies
                .iter()
                .map(|&f| frequency_response(&car, response, &input, f))
                .collect();
            let (peak, at) =
                values
                    .iter()
                    .zip(&frequencies)
                    .fold((0.0, frequencies[0]), |best, (h, &f)| {
                        if h.norm() > best.0 {
                            (h.norm(), f)
                        } else {
                            best
                        }
                    });
            writeln!(
                out,
                "fullcar frf: {} per metre of road at {description}, {} to {} Hz ({} points); the linear model, tyres in contact",
                response.name(),
                frequencies[0],
                frequencies[frequencies.len() - 1],
                frequencies.len()
            )?;
            writeln!(
                out,
                "  largest |H| = {peak:.5e} ({})/m at {at:.4} Hz",
                response.unit()
            )?;
            frf_figure(response, &description, &frequencies, &values)
        }
    };

    if let (Some(slot), Some(path)) = (csv, &args.out) {
        outputs.write(slot, |w| write_figure_csv(w, &figure))?;
        writeln!(out, "data written to {}", super::shown(path))?;
    }
    for (slot, path) in plots {
        save_figure(&figure, &mut outputs, slot)?;
        writeln!(out, "figure written to {}", path.display())?;
    }
    let mut report = super::report(&outputs);
    outputs.commit()?;
    report.write_all(&out)?;
    note.print();
    Ok(())
}
