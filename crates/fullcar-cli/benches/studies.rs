//! Benchmark of everything `reproduce` does, figures included (target ≤ 2 s on 2 cores): both
//! studies with the paper's linear tyres and again with unilateral ones, Figures 3-9 and the
//! summary. The sweeps alone are benchmarked in the core crate (`crates/fullcar/benches`).

use fullcar::analysis::{
    StudySettings, explain_peaks, ledger, mass_study, speed_study, unilateral_study,
};
use fullcar::model::{ModelVariant, Params};
use fullcar::numerics::Method;
use fullcar_cli::output::{
    comfort_figure, contact_figure, paper_figures, render_png, render_svg, summary_markdown,
    write_figure_csv,
};

fn main() {
    divan::main();
}

fn settings() -> StudySettings {
    StudySettings {
        params: Params::default(),
        road: Default::default(),
        dt: 0.001,
        method: Method::Exact,
        variant: ModelVariant::Energy,
        nonlinear: Default::default(),
        comfort: Default::default(),
        scale_inertia: false,
    }
}

#[divan::bench(sample_count = 10)]
fn reproduce_everything(bencher: divan::Bencher) {
    let settings = settings();
    let dir = tempfile::tempdir().unwrap();
    bencher.bench(|| {
        let mass = mass_study(&settings).unwrap();
        let speed = speed_study(&settings, &|_| {}).unwrap();
        let results = ledger(&settings, &mass, &speed);
        let mut figures = paper_figures(&mass, &speed);
        figures.push(comfort_figure(&speed));
        let unilateral = unilateral_study(&settings).unwrap();
        figures.push(contact_figure(&speed, &unilateral.speed));
        for figure in figures {
            let stem = dir.path().join(&figure.name);
            let mut csv =
                std::io::BufWriter::new(std::fs::File::create(stem.with_extension("csv")).unwrap());
            write_figure_csv(&mut csv, &figure).unwrap();
            render_png(&figure, &stem.with_extension("png")).unwrap();
            render_svg(&figure, &stem.with_extension("svg")).unwrap();
        }
        let explanations = explain_peaks(&settings, &speed).unwrap();
        summary_markdown(
            &results,
            &explanations,
            &mass,
            &speed,
            &settings,
            Some(&unilateral),
            None,
            &[],
            &Default::default(),
        )
    });
}
