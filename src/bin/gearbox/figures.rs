//! PNG figures of the paper's case, like its Figures 6–10: velocity traces
//! of sun, planet and ring, healthy against cracked, and the spectra around
//! the mesh frequency with the side bands that were found marked. Drawn with
//! plotters (bitmap backend) and the embedded DejaVu Sans, so nothing outside
//! the binary is needed.

use std::path::Path;

use planetary_gearbox::analysis::Spectrum;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde_json::Value;

const FONT: &str = "sans-serif";
const HEALTHY: RGBColor = RGBColor(31, 119, 180);
const CRACKED: RGBColor = RGBColor(214, 39, 40);
/// Side-band families as the report names them, with their colours.
const FAMILIES: [(&str, RGBColor); 5] = [
    ("bearing", RGBColor(31, 119, 180)),
    ("sun_fault", RGBColor(214, 39, 40)),
    ("sun_shaft", RGBColor(255, 127, 14)),
    ("carrier", RGBColor(44, 160, 44)),
    ("planet_pass", RGBColor(148, 103, 189)),
];

/// A velocity trace of one body: its label, its output name and the samples
/// of the healthy and the cracked case [m/s].
pub struct Trace<'a> {
    pub body: &'a str,
    pub name: &'a str,
    pub healthy: &'a [f64],
    pub cracked: &'a [f64],
    /// Peak values [mm/s], healthy and cracked, and the paper's.
    pub peaks: [f64; 2],
    pub paper: [f64; 2],
}

/// One spectrum panel: the case, its spectrum and the side bands found
/// (the report's object of families).
pub struct SpectrumPanel<'a> {
    pub case: &'a str,
    pub spectrum: &'a Spectrum,
    pub bands: &'a Value,
}

fn drawing(e: impl std::fmt::Display) -> String {
    format!("drawing a figure: {e}")
}

/// Makes the embedded font known to plotters (once per process).
fn register_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "the embedded DejaVu Sans font does not load".to_string())
    })
    .clone()
}

/// The healthy and cracked velocities over `span` [s] from the first sample
/// (`time` [s]), one panel per body.
pub fn velocity_figure(
    path: &Path,
    time: &[f64],
    span: f64,
    traces: &[Trace],
) -> Result<(), String> {
    register_font()?;
    let root = BitMapBackend::new(path, (1100, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(drawing)?;
    let t0 = time.first().copied().unwrap_or(0.0);
    let keep = time.iter().take_while(|&&t| t - t0 <= span).count();
    let ms: Vec<f64> = time[..keep].iter().map(|t| (t - t0) * 1e3).collect();
    let panels = root.split_evenly((traces.len(), 1));
    for (area, tr) in panels.iter().zip(traces) {
        // The healthy line is drawn wider, so that it shows around the
        // cracked one where the two nearly coincide.
        let series = [
            (tr.healthy, HEALTHY, 3, "healthy"),
            (tr.cracked, CRACKED, 1, "cracked sun"),
        ];
        let extent = series
            .iter()
            .flat_map(|(s, ..)| s[..keep].iter())
            .fold(0.0f64, |m, v| m.max(v.abs() * 1e3))
            .max(1e-9);
        let caption = format!(
            "{} ({}): peak {:.2} / {:.2} mm/s (paper {} / {})",
            tr.body, tr.name, tr.peaks[0], tr.peaks[1], tr.paper[0], tr.paper[1]
        );
        let mut chart = ChartBuilder::on(area)
            .caption(caption, (FONT, 16))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..span * 1e3, -1.1 * extent..1.1 * extent)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_desc("time [ms] (two revolutions of the sun relative to the carrier)")
            .y_desc("velocity [mm/s]")
            .label_style((FONT, 12))
            .draw()
            .map_err(drawing)?;
        for (s, color, width, label) in series {
            let points = ms.iter().zip(s).map(|(&t, &v)| (t, v * 1e3));
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(width)))
                .map_err(drawing)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        legend(&mut chart)?;
    }
    root.present().map_err(drawing)
}

fn legend<'a, 'b: 'a, Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut ChartContext<
        'a,
        BitMapBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, Y>,
    >,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 12))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(drawing)
}

/// Amplitude spectra from 0.5 to 1.5 mesh frequencies (log scale), one panel
/// per case, with the side bands found and the mesh frequency marked.
pub fn spectrum_figure(
    path: &Path,
    title: &str,
    mesh_hz: f64,
    panels: &[SpectrumPanel],
) -> Result<(), String> {
    register_font()?;
    let root = BitMapBackend::new(path, (1100, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(drawing)?;
    let areas = root.split_evenly((panels.len(), 1));
    let (f0, f1) = (0.5 * mesh_hz, 1.5 * mesh_hz);
    for (area, panel) in areas.iter().zip(panels) {
        spectrum_panel(area, title, mesh_hz, (f0, f1), panel)?;
    }
    root.present().map_err(drawing)
}

fn spectrum_panel(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    mesh_hz: f64,
    (f0, f1): (f64, f64),
    panel: &SpectrumPanel,
) -> Result<(), String> {
    let s = panel.spectrum;
    let points: Vec<(f64, f64)> = s
        .frequency_hz
        .iter()
        .zip(&s.amplitude)
        .filter(|(f, a)| (f0..=f1).contains(*f) && **a > 0.0)
        .map(|(&f, &a)| (f, a))
        .collect();
    let top = points.iter().fold(f64::MIN_POSITIVE, |m, p| m.max(p.1));
    let (lo, hi) = (top * 1e-6, top * 3.0);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{title}, {}", panel.case), (FONT, 16))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(70)
        .build_cartesian_2d(f0..f1, (lo..hi).log_scale())
        .map_err(drawing)?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .label_style((FONT, 12))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(drawing)?;
    for (family, color) in FAMILIES {
        let found: Vec<f64> = panel.bands[family]
            .as_array()
            .map(|b| {
                b.iter()
                    .filter_map(|x| x["frequency_hz"].as_f64())
                    .collect()
            })
            .unwrap_or_default();
        if found.is_empty() {
            continue;
        }
        let label = format!("{family} side bands ({})", found.len());
        let lines = found
            .into_iter()
            .map(move |f| PathElement::new(vec![(f, lo), (f, hi)], color.mix(0.6)));
        chart
            .draw_series(lines)
            .map_err(drawing)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    chart
        .draw_series(LineSeries::new(points, BLACK))
        .map_err(drawing)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(mesh_hz, lo), (mesh_hz, hi)],
            6,
            4,
            BLACK.into(),
        ))
        .map_err(drawing)?
        .label(format!("f_m = {mesh_hz:.2} Hz"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    legend(&mut chart)
}
