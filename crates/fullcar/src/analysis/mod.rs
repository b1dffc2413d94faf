//! Analysis: what is read off runs — peaks, and sweeps of peaks over a parameter.

mod comfort;
mod control;
mod designs;
mod frf;
mod history;
mod ledger;
mod matrices;
mod modes;
mod optimise;
mod outputs;
mod peaks;
mod run;
mod spectral;
mod studies;
mod sweep;
mod units;

pub use comfort::{
    AxisComfort, COMFORT_BANDS, CREST_LIMIT, Comfort, ComfortError, ComfortSettings,
    DEFLECTION_ELEMENTS, GRAVITY, ISO_WINDOW, N_DEFLECTIONS, RoadHolding, WorkingSpace,
    comfort_band, static_tyre_loads,
};
pub use control::{
    ActuatorMetrics, CornerForces, LinearModel, LqrDesign, actuator_metrics, closed_loop,
    linear_model, lqr_design,
};
pub use designs::{
    DesignComparison, DesignRow, Estimate, REPORT_DISTANCE, REPORT_SEEDS, compare_designs,
};
pub use frf::{
    Derivative, FREQUENCIES, FrfError, MAX_FREQUENCIES, Response, RoadInput, check_frequencies,
    frequency_response, log_frequencies, steady_state_against_speed, unwrapped_phase_deg,
};
pub use history::TimeHistory;
pub use ledger::{
    ClaimCheck, LOCATION_TOLERANCE, Margin, Quantity, READING_TOLERANCE, SIMILARITY_TOLERANCE,
    Study, TREND_TOLERANCE, Verdict, ledger, verdict_counts,
};
pub use matrices::{NamedMatrix, model_matrices};
pub use modes::{
    DampedKind, DampedMode, Shares, UndampedMode, damped_modes, mode_label, mode_label_with_wheels,
    resonant_speed, undamped_modes, wheel_pattern,
};
pub use optimise::{
    Constraint, Design, Evaluation, Front, Lift, MAX_FRONT_DESIGNS, MAX_SEARCH_SAMPLES,
    OptimiseError, OptimiseSettings, Optimum, ROAD_HOLDING, Relation, SeedCheck, Variable,
    check_on_seeds, judged_spectrally, lifts, minimise_bounded, non_dominated, optimise,
    optimise_with_progress, pareto_front, pareto_front_with_progress, search_evaluations,
};
pub use outputs::{
    Outputs, OutputsError, Peaks, Plan, PlanError, RunSummary, simulate_and_summarise,
    simulate_and_summarise_until,
};
pub use peaks::{Peak, ResponsePeaks, peaks};
pub use run::{
    AnalysisError, Run, RunWarning, run, run_until, sampling_warnings, track_width_warning,
};
pub use spectral::{
    RoadSpectrum, SpectralError, SpectralResponse, SpectralSettings, TrackSpectrum, response_psds,
    spectral_model, spectral_response, spectral_sweep,
};
pub use studies::{
    ISO_2631_LEVEL, MassStudy, PeakExplanation, STUDY_DURATION, STUDY_MASSES, STUDY_SPEED,
    STUDY_SPEEDS, SpeedStudy, StudySettings, UnilateralStudy, explain_peaks, mass_study,
    settling_distance, speed_study, study_car, unilateral_study,
};
pub use sweep::{
    ENSEMBLE_SUFFIXES, MAX_SWEEP_SAMPLES, MAX_SWEEP_VALUES, RunLength, SweepBase, SweepError,
    ensemble_columns, ensemble_statistics, range, seed_range, sweep, sweep_seeds,
    sweep_seeds_until, sweep_until,
};
pub use units::column_unit;
