//! `gearbox simulate` and `gearbox paper`.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use planetary_gearbox::analysis::{
    amplitude_spectrum, indicators, order_spectrum, peak, peak_near, rms, sideband_energy_ratio,
    sidebands, Spectrum, Window,
};
use planetary_gearbox::dynamics::run::{characteristic_frequencies, CharacteristicFrequencies};
use planetary_gearbox::dynamics::{
    record, resolving_sample_rate, AntiAlias, DynamicModel, Recording, RunSpec,
};
use planetary_gearbox::gear::{overload_message, PlanetaryGeometry, RatingValues, SetRating};
use planetary_gearbox::params::{CrackedGear, Params};
use serde_json::{json, Value};

/// The velocities compared with the paper: carrier-frame y of sun and ring
/// (the coordinates of the paper's model, whose spectra show the mesh
/// frequency itself) and planet 1's tangential velocity.
const COMPARED: [(&str, &str); 3] = [
    ("sun", "sun.rotating.vy"),
    ("planet", "planet[1].vy"),
    ("ring", "ring.rotating.vy"),
];

/// The paper's numbers (healthy, cracked) in mm/s.
const PAPER_PEAKS: [(f64, f64); 3] = [(5.25, 8.77), (2.83, 3.95), (0.295, 0.362)];

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The measurement chain the command line asks for.
#[derive(Debug, Clone, Copy)]
pub enum ChainChoice {
    /// `--cutoff` (0 with `--raw`): exactly this cut-off \[Hz\].
    Cutoff(f64),
    /// The configured `measurement.cutoff`, lowered to what the sample rate
    /// carries.
    Configured,
    /// The widest band the sample rate carries.
    Widest,
}

pub struct SimulateArgs<'a> {
    pub duration: f64,
    pub settle: f64,
    /// `None`: [`resolving_sample_rate`], which resolves every mode. Any rate
    /// is recorded band-limited through the measurement chain (see
    /// [`with_chain`]); raw point samples below the resolving rate describe
    /// an aliased copy of the vibration and get a warning.
    pub sample_rate: Option<f64>,
    pub ramp_to_rpm: Option<f64>,
    pub csv: Option<&'a Path>,
    pub json: bool,
    pub chain: ChainChoice,
}

/// `p` with the measurement chain of `choice` for a record at `sample_rate`,
/// and what the user is told about it: a chain the rate cannot carry gets a
/// warning (asked for with `--cutoff`) or is lowered to the widest band the
/// rate carries (configured), and point samples below the rate that resolves
/// every mode get a warning.
fn with_chain(
    p: &Params,
    choice: ChainChoice,
    sample_rate: f64,
    resolving: f64,
) -> (Params, Vec<String>) {
    let mut p = p.clone();
    let mut told = Vec::new();
    let carried = AntiAlias::carried_by(sample_rate).cutoff_hz();
    let asked = match choice {
        ChainChoice::Cutoff(hz) => hz,
        ChainChoice::Configured => p.measurement_cutoff,
        ChainChoice::Widest => carried,
    };
    p.measurement_cutoff = asked;
    if asked > carried {
        match choice {
            ChainChoice::Cutoff(_) => {
                let band = AntiAlias::butterworth(asked);
                told.push(format!(
                    "--sample-rate {sample_rate} Hz cannot carry the {asked} Hz band of --cutoff: it needs {} Hz or more, or else what lies from {} Hz up folds onto the band attenuated less than a hundredfold (the widest band this rate carries is {carried:.1} Hz)",
                    band.lowest_sample_rate_hz(),
                    sample_rate - band.passband_edge_hz(),
                ));
            }
            ChainChoice::Configured | ChainChoice::Widest => {
                told.push(format!(
                    "measurement.cutoff {asked} Hz lowered to {carried:.1} Hz, the widest band --sample-rate {sample_rate} Hz carries (--cutoff keeps a band, --raw records point samples)"
                ));
                p.measurement_cutoff = carried;
            }
        }
    }
    if p.measurement_cutoff == 0.0 && sample_rate < resolving {
        told.push(format!(
            "--sample-rate {sample_rate} Hz is below {resolving} Hz, the rate that resolves every mode of this gear set (2.5 times its highest natural frequency): the record holds point samples with no anti-alias filter, so the vibration above {} Hz folds into its band, and its peaks, spectra and RMS describe the folded signal",
            sample_rate / 2.0
        ));
    }
    (p, told)
}

pub fn run_simulate(p: &Params, a: &SimulateArgs<'_>) -> super::CliResult {
    let final_speed = a
        .ramp_to_rpm
        .map_or(p.operating_input_speed, |rpm| rpm * 2.0 * PI / 60.0);
    let resolving = resolving_sample_rate(p).map_err(err)?;
    let sample_rate = a.sample_rate.unwrap_or(resolving);
    let (p, told) = with_chain(p, a.chain, sample_rate, resolving);
    let p = &p;
    super::warn_all(&told);
    let start = Instant::now();
    let rec = record(
        p,
        &RunSpec {
            settle: a.settle,
            duration: a.duration,
            sample_rate,
            final_speed,
        },
    )
    .map_err(err)?;
    let wall = start.elapsed().as_secs_f64();
    super::warn_all(&rec.notes);
    let rating = Rating::of(&rec);
    if let Some(warning) = rating.as_ref().and_then(Rating::warning) {
        super::warn_all(&[warning]);
    }
    if let Some(path) = a.csv {
        write_csv(path, &rec)?;
    }
    let stats: Vec<Value> = rec
        .names
        .iter()
        .zip(&rec.series)
        .map(|(n, s)| {
            Ok(json!({"name": n, "peak": peak(s).map_err(err)?, "rms": rms(s).map_err(err)?}))
        })
        .collect::<Result<_, String>>()?;
    let mut out = json!({
        "duration_s": a.duration, "settle_s": a.settle, "sample_rate_hz": sample_rate,
        "measurement_cutoff_hz": p.measurement_cutoff,
        "final_speed_rad_s": final_speed, "steps": rec.stats[0], "rejected_steps": rec.stats[1],
        "rhs_evaluations": rec.stats[2], "wall_time_s": wall,
        "real_time_factor": (a.settle + a.duration) / wall, "outputs": stats,
    });
    if let Some(r) = &rating {
        out["rating_smallest_safety"] = r.smallest_safety();
    }
    if a.ramp_to_rpm.is_some() {
        out["order_spectrum"] = order_tracked(p, &rec)?;
    }
    if a.json {
        return Ok(format!("{out}\n"));
    }
    let mut s = format!(
        "simulated {:.3} s ({:.3} s settling) in {wall:.3} s: {:.1}× real time, {} steps\n",
        a.settle + a.duration,
        a.settle,
        (a.settle + a.duration) / wall,
        rec.stats[0]
    );
    for name in COMPARED
        .iter()
        .map(|c| c.1)
        .chain(["sensor.acceleration", "output_torque"])
    {
        if let Some(x) = rec.series(name) {
            let _ = writeln!(
                s,
                "  {name:<20} peak {:.6e}  rms {:.6e}",
                peak(x).map_err(err)?,
                rms(x).map_err(err)?
            );
        }
    }
    if let Some(r) = &rating {
        let _ = writeln!(
            s,
            "  ISO 6336 rating, smallest safety factors: {}",
            r.smallest_safety()
        );
    }
    Ok(s)
}

/// The record's ISO 6336 rating at its most loaded sample.
struct Rating {
    time: f64,
    values: RatingValues,
}

impl Rating {
    fn of(rec: &Recording) -> Option<Rating> {
        let series: Vec<&[f64]> = SetRating::OUTPUTS
            .iter()
            .map(|(name, ..)| rec.series(&format!("rating.{name}")))
            .collect::<Option<_>>()?;
        let smallest = |i: usize| {
            series
                .iter()
                .skip(1)
                .step_by(2)
                .fold(f64::INFINITY, |m, x| m.min(x[i]))
        };
        let worst = (0..rec.time.len()).min_by(|&a, &b| smallest(a).total_cmp(&smallest(b)))?;
        Some(Rating {
            time: rec.time[worst],
            values: std::array::from_fn(|k| series[k][worst]),
        })
    }

    /// The warning for a load beyond the rating, at its time.
    fn warning(&self) -> Option<String> {
        overload_message(&self.values).map(|m| format!("at t = {:.6} s {m}", self.time))
    }

    /// The safety factors at the most loaded sample, by name.
    fn smallest_safety(&self) -> Value {
        let pairs = SetRating::OUTPUTS
            .iter()
            .zip(&self.values)
            .skip(1)
            .step_by(2);
        Value::Object(
            pairs
                .map(|((name, ..), x)| (format!("rating.{name}"), json!(x)))
                .collect(),
        )
    }
}

/// Samples per revolution per mesh order in the order spectrum: twice the
/// four mesh harmonics it shows.
const ORDER_SAMPLES_PER_MESH_ORDER: usize = 8;

/// Order spectrum of the sensor signal over the carrier angle (run-ups),
/// resampled at [`ORDER_SAMPLES_PER_MESH_ORDER`] times the mesh order per
/// revolution (to a power of two), so that its first four mesh harmonics
/// lie below the resampled signal's Nyquist order.
fn order_tracked(p: &Params, rec: &Recording) -> Result<Value, String> {
    let g = PlanetaryGeometry::new(p).map_err(err)?;
    let zs = f64::from(g.sun.teeth);
    let zr = f64::from(g.ring.teeth);
    let carrier_angle: Vec<f64> = rec.angle.iter().map(|a| a * zs / zr).collect();
    let x = rec
        .series("sensor.acceleration")
        .ok_or("no sensor output")?;
    let per_revolution = (ORDER_SAMPLES_PER_MESH_ORDER * g.ring.teeth as usize).next_power_of_two();
    let spec = order_spectrum(x, &carrier_angle, per_revolution, Window::Hann).map_err(err)?;
    Ok(
        json!({"orders_per_carrier_revolution": spec.frequency_hz, "amplitude": spec.amplitude,
              "mesh_order": zr}),
    )
}

fn write_csv(path: &Path, rec: &Recording) -> Result<(), String> {
    let mut s = String::from("time");
    for n in &rec.names {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
    for (i, t) in rec.time.iter().enumerate() {
        let _ = write!(s, "{t}");
        for series in &rec.series {
            let _ = write!(s, ",{}", series[i]);
        }
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// One case of the paper: recording, peaks, spectrum, side bands, indicators.
struct Case {
    rec: Recording,
    peaks_mm_s: [f64; 3],
    spectrum: Spectrum,
    sensor_spectrum: Spectrum,
    mesh_amplitude: f64,
    ser: f64,
    bands: Value,
    indicators: Value,
}

/// Side-band orders searched on each side of the mesh line.
const SIDEBAND_ORDERS: u32 = 3;

/// A family of side bands searched around f_m: the report's key, the
/// figures' symbol, what its spacing is, the spacing \[Hz\], and whether the
/// sensor's spectrum is searched for it too (the sun's is for every family).
struct SidebandFamily {
    key: &'static str,
    symbol: &'static str,
    meaning: &'static str,
    spacing: f64,
    in_sensor: bool,
}

fn families(f: &CharacteristicFrequencies) -> [SidebandFamily; 6] {
    let family = |key, symbol, meaning, spacing, in_sensor| SidebandFamily {
        key,
        symbol,
        meaning,
        spacing,
        in_sensor,
    };
    [
        family(
            "bearing",
            "B",
            "planet bearing ball pass f_b",
            f.planet_bearing,
            true,
        ),
        family(
            "sun_fault",
            "F",
            "cracked tooth meets a planet N(f_s − f_c)",
            f.sun_fault,
            true,
        ),
        family("sun_shaft", "S", "sun shaft f_s", f.sun_shaft, false),
        family(
            "planet_pass",
            "P",
            "planet passes N·f_c",
            f.planet_pass,
            true,
        ),
        family(
            "sun_relative",
            "R",
            "sun relative to carrier f_s − f_c",
            f.sun_shaft - f.carrier,
            false,
        ),
        family("carrier", "C", "carrier f_c", f.carrier, true),
    ]
}

/// Settling and recording lengths of the paper case \[s\]: settling well past
/// the slowest decay, recording 9 carrier revolutions at 1000 rpm.
const PAPER_SETTLE: f64 = 0.3;
const PAPER_RECORD: f64 = 2.0;

fn run_case(p: &Params, f: &CharacteristicFrequencies, sample_rate: f64) -> Result<Case, String> {
    let rec = record(
        p,
        &RunSpec {
            settle: PAPER_SETTLE,
            duration: PAPER_RECORD,
            sample_rate,
            final_speed: p.operating_input_speed,
        },
    )
    .map_err(err)?;
    let mut peaks = [0.0; 3];
    for (k, (_, name)) in COMPARED.iter().enumerate() {
        peaks[k] = peak(rec.series(name).ok_or("missing output")?).map_err(err)? * 1e3;
    }
    let sun = rec.series(COMPARED[0].1).ok_or("missing output")?;
    let spectrum = amplitude_spectrum(sun, sample_rate, Window::Hann).map_err(err)?;
    let sensor = rec.series("sensor.acceleration").ok_or("missing output")?;
    let sensor_spectrum = amplitude_spectrum(sensor, sample_rate, Window::Hann).map_err(err)?;
    let mesh_amplitude = peak_near(&spectrum, f.mesh, 2.0).map_or(0.0, |(_, a)| a);
    let band = |spec: &Spectrum, spacing: f64| -> Value {
        sidebands(spec, f.mesh, spacing, SIDEBAND_ORDERS, 3.0)
            .iter()
            .filter(|b| b.found)
            .map(|b| json!({"order": b.order, "frequency_hz": b.frequency_hz, "amplitude": b.amplitude}))
            .collect()
    };
    let group = |spec: &Spectrum, sensor: bool| -> Value {
        families(f)
            .iter()
            .filter(|fam| fam.in_sensor || !sensor)
            .map(|fam| (fam.key.to_string(), band(spec, fam.spacing)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    let bands = json!({
        "sun_velocity": group(&spectrum, false),
        "sensor_acceleration": group(&sensor_spectrum, true),
    });
    let g = PlanetaryGeometry::new(p).map_err(err)?;
    let ind = indicators(sensor, sample_rate, f.carrier, g.ring.teeth, 1).map_err(err)?;
    Ok(Case {
        ser: sideband_energy_ratio(&spectrum, f.mesh, f.sun_fault, 1),
        indicators: json!({"signal": "sensor.acceleration", "tsa": "carrier revolutions",
            "rms": ind.rms, "peak": ind.peak, "crest_factor": ind.crest_factor, "kurtosis": ind.kurtosis,
            "fm0": nan_null(ind.fm0), "fm4": nan_null(ind.fm4), "na4": nan_null(ind.na4),
            "sideband_energy_ratio_tsa": nan_null(ind.sideband_energy_ratio), "records": ind.records}),
        rec,
        peaks_mm_s: peaks,
        spectrum,
        sensor_spectrum,
        mesh_amplitude,
        bands,
    })
}

fn nan_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The paper case's measurement chain unless the command line or the
/// configuration asks for one: the widest band its samples carry. The
/// paper's peaks are of its unfiltered solution, so the comparison keeps the
/// content up to the top modes; the chain removes what would fold.
fn paper_chain(p: &Params, asked: ChainChoice) -> ChainChoice {
    match asked {
        ChainChoice::Configured if p.measurement_cutoff == Params::default().measurement_cutoff => {
            ChainChoice::Widest
        }
        other => other,
    }
}

pub fn run_paper(
    p: &Params,
    chain: ChainChoice,
    json_out: bool,
    out: Option<&Path>,
) -> super::CliResult {
    // One rate for both cases, the healthy set's (the crack moves the mean
    // mesh stiffness, hence the top mode, by far less than the rounding).
    let sample_rate = resolving_sample_rate(p).map_err(err)?;
    let (p, told) = with_chain(p, paper_chain(p, chain), sample_rate, sample_rate);
    super::warn_all(&told);
    let p = &p;
    let healthy = Params {
        crack_gear: CrackedGear::None,
        ..p.clone()
    };
    let cracked = Params {
        crack_gear: CrackedGear::Sun,
        ..p.clone()
    };
    let f = characteristic_frequencies(p).map_err(err)?;
    let start = Instant::now();
    let h = run_case(&healthy, &f, sample_rate)?;
    let c = run_case(&cracked, &f, sample_rate)?;
    let wall = start.elapsed().as_secs_f64();
    // The start notes of both cases, each once: a note on the operating
    // point (e.g. at zero torque) comes from both.
    let mut notes: Vec<String> = Vec::new();
    for note in h.rec.notes.iter().chain(&c.rec.notes) {
        if !notes.contains(note) {
            notes.push(note.clone());
        }
    }
    super::warn_all(&notes);
    let peaks = |case: &Case| json!({"sun": case.peaks_mm_s[0], "planet": case.peaks_mm_s[1], "ring": case.peaks_mm_s[2]});
    let measured_mesh = peak_near(&h.spectrum, f.mesh, 2.0).map_or(f.mesh, |(fr, _)| fr);
    let report = json!({
        "mesh_frequency_hz": f.mesh,
        "sample_rate_hz": sample_rate,
        "measurement_cutoff_hz": p.measurement_cutoff,
        "mesh_frequency_measured_hz": measured_mesh,
        "bearing_frequency_hz": f.planet_bearing,
        "characteristic_frequencies_hz": {"mesh": f.mesh, "sun_shaft": f.sun_shaft, "carrier": f.carrier,
            "sun_fault": f.sun_fault, "planet_pass": f.planet_pass, "planet_bearing": f.planet_bearing},
        "compared_velocities": COMPARED.iter().map(|c| c.1).collect::<Vec<_>>(),
        "peak_velocity_mm_s": {"healthy": peaks(&h), "cracked": peaks(&c)},
        "paper_peak_velocity_mm_s": {
            "healthy": {"sun": PAPER_PEAKS[0].0, "planet": PAPER_PEAKS[1].0, "ring": PAPER_PEAKS[2].0},
            "cracked": {"sun": PAPER_PEAKS[0].1, "planet": PAPER_PEAKS[1].1, "ring": PAPER_PEAKS[2].1}},
        "mesh_amplitude_mm_s": {"healthy": h.mesh_amplitude * 1e3, "cracked": c.mesh_amplitude * 1e3},
        "sideband_energy_ratio": {"healthy": h.ser, "cracked": c.ser},
        "sidebands": {"healthy": h.bands, "cracked": c.bands},
        "indicators": {"healthy": h.indicators, "cracked": c.indicators},
        "wall_time_s": wall,
    });
    if let Some(dir) = out {
        write_paper_files(dir, &report, &f, sample_rate, &cracked, [&h, &c])?;
    }
    if json_out {
        return Ok(format!("{report}\n"));
    }
    let recording = (sample_rate, p.measurement_cutoff);
    Ok(paper_table(&f, measured_mesh, [&h, &c], recording, wall))
}

fn paper_table(
    f: &CharacteristicFrequencies,
    measured: f64,
    [h, c]: [&Case; 2],
    (rate, cutoff): (f64, f64),
    wall: f64,
) -> String {
    let mut s = String::from("quantity                         paper      model (healthy)   model (cracked)   paper (cracked)\n");
    let _ = writeln!(
        s,
        "mesh frequency [Hz]              334.68     {:<17.2} {:<17.2}",
        f.mesh, measured
    );
    let _ = writeln!(
        s,
        "bearing frequency [Hz]           118.1      {:<17.2}",
        f.planet_bearing
    );
    for (k, (name, _)) in COMPARED.iter().enumerate() {
        let _ = writeln!(
            s,
            "peak velocity {name:<7} [mm/s]     {:<10} {:<17.3} {:<17.3} {}",
            PAPER_PEAKS[k].0, h.peaks_mm_s[k], c.peaks_mm_s[k], PAPER_PEAKS[k].1
        );
    }
    let _ = writeln!(
        s,
        "sideband energy ratio (sun vy)              {:<17.4} {:<17.4}",
        h.ser, c.ser
    );
    for (label, case) in [("healthy", h), ("cracked", c)] {
        let _ = writeln!(
            s,
            "side bands around f_m, {label}: {}",
            case.bands["sun_velocity"]
        );
    }
    let _ = writeln!(
        s,
        "(velocities: {}; sampled at {rate} Hz, resolving the highest mode, through a {cutoff:.1} Hz anti-alias chain; both cases in {wall:.2} s)",
        COMPARED.map(|c| c.1).join(", ")
    );
    s
}

fn write_paper_files(
    dir: &Path,
    report: &Value,
    f: &CharacteristicFrequencies,
    sample_rate: f64,
    cracked: &Params,
    [h, c]: [&Case; 2],
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let write = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
    };
    write("paper.json", format!("{report}\n"))?;
    let names: Vec<&str> = COMPARED
        .iter()
        .map(|c| c.1)
        .chain(["sensor.acceleration"])
        .collect();
    for (label, case) in [("healthy", h), ("cracked", c)] {
        let mut s = format!("time,{}\n", names.join(","));
        let cols: Vec<&[f64]> = names.iter().filter_map(|n| case.rec.series(n)).collect();
        for (i, t) in case.rec.time.iter().enumerate() {
            let _ = write!(s, "{t}");
            for col in &cols {
                let _ = write!(s, ",{}", col[i]);
            }
            s.push('\n');
        }
        write(&format!("paper_{label}_time.csv"), s)?;
        let mut s =
            String::from("frequency_hz,sun_rotating_vy_amplitude,sensor_acceleration_amplitude\n");
        for (i, fr) in case.spectrum.frequency_hz.iter().enumerate() {
            let _ = writeln!(
                s,
                "{fr},{},{}",
                case.spectrum.amplitude[i], case.sensor_spectrum.amplitude[i]
            );
        }
        write(&format!("paper_{label}_spectrum.csv"), s)?;
    }
    write_paper_figures(dir, f, sample_rate, cracked, h, c)
}

/// paper_velocity.png (Figures 6–8), paper_spectrum.png (Figures 9–10) and
/// paper_sensor.png (the housing signal with its side bands), and their
/// layout in figures.json: each one's size and the pixel rectangles of its
/// panels' plot areas, outside which nothing but text and axes is drawn.
fn write_paper_figures(
    dir: &Path,
    f: &CharacteristicFrequencies,
    sample_rate: f64,
    cracked: &Params,
    h: &Case,
    c: &Case,
) -> Result<(), String> {
    use super::figures::{spectrum_figure, velocity_figure, Family, SpectrumPanel, Trace};
    let span = 2.0 / (f.sun_shaft - f.carrier);
    let mut traces = Vec::new();
    for (k, (body, name)) in COMPARED.iter().enumerate() {
        traces.push(Trace {
            body,
            name,
            healthy: h.rec.series(name).ok_or("missing output")?,
            cracked: c.rec.series(name).ok_or("missing output")?,
            peaks: [h.peaks_mm_s[k], c.peaks_mm_s[k]],
            paper: [PAPER_PEAKS[k].0, PAPER_PEAKS[k].1],
        });
    }
    let mut layout = serde_json::Map::new();
    let file = "paper_velocity.png";
    let contacts = crack_spans(cracked, &c.rec)?;
    let drawn = velocity_figure(&dir.join(file), &h.rec.time, span, &traces, &contacts)?;
    layout.insert(file.into(), drawn.to_json());
    let families = families(f);
    let found = |bands: &Value| -> Vec<(i64, f64, f64)> {
        bands
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|b| {
                Some((
                    b["order"].as_i64()?,
                    b["frequency_hz"].as_f64()?,
                    b["amplitude"].as_f64()?,
                ))
            })
            .collect()
    };
    for (file, title, group, spectrum) in [
        (
            "paper_spectrum.png",
            "Sun velocity (carrier-frame y) amplitude spectrum [m/s]; side bands found at f_m + n·Δ labelled by family and n",
            "sun_velocity",
            (|case: &Case| &case.spectrum) as fn(&Case) -> &Spectrum,
        ),
        (
            "paper_sensor.png",
            "Housing sensor acceleration amplitude spectrum [m/s²]; side bands found at f_m + n·Δ labelled by family and n",
            "sensor_acceleration",
            |case: &Case| &case.sensor_spectrum,
        ),
    ] {
        let panels = [("healthy", h), ("cracked", c)].map(|(label, case)| SpectrumPanel {
            case: label,
            cracked: label == "cracked",
            spectrum: spectrum(case),
            families: families
                .iter()
                .filter_map(|fam| {
                    let bands = case.bands[group].get(fam.key)?;
                    Some(Family {
                        key: fam.key,
                        symbol: fam.symbol,
                        meaning: fam.meaning,
                        spacing_hz: fam.spacing,
                        found: found(bands),
                    })
                })
                .collect(),
        });
        let drawn = spectrum_figure(
            &dir.join(file),
            title,
            f.mesh,
            SIDEBAND_ORDERS,
            sample_rate,
            &panels,
        )?;
        layout.insert(file.into(), drawn.to_json());
    }
    let path = dir.join("figures.json");
    std::fs::write(&path, format!("{}\n", Value::Object(layout)))
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// The stretches of the recording during which the cracked tooth is in
/// contact with a planet's mesh ([`DynamicModel::crack_contacts`]), to the
/// sample, labelled by the planet.
fn crack_spans(p: &Params, rec: &Recording) -> Result<Vec<super::figures::CrackSpan>, String> {
    let model = DynamicModel::new(p).map_err(err)?;
    let t0 = rec.time.first().copied().unwrap_or(0.0);
    let mut spans = Vec::new();
    for contact in model.crack_contacts() {
        let touching: Vec<bool> = rec
            .angle
            .iter()
            .map(|&a| contact.touches(model.mesh_position(a)))
            .collect();
        // Runs of touching samples: from the first to the last of each.
        let mut i = 0;
        while i < touching.len() {
            if !touching[i] {
                i += 1;
                continue;
            }
            let end = touching[i..].iter().take_while(|&&x| x).count() + i;
            spans.push(super::figures::CrackSpan {
                label: format!("P{}", contact.planet + 1),
                from: rec.time[i] - t0,
                to: rec.time[end - 1] - t0,
            });
            i = end;
        }
    }
    Ok(spans)
}
