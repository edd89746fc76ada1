//! A communication step longer than the anti-alias filters protect: one
//! fmi2Warning per instance (again after fmi2Reset), whose message names the
//! cut-off that step needs; steps the chain protects, or a chain set for the
//! step, stay fmi2OK (docs/fmu.md, "Communication steps and the measurement
//! chain").

mod support {
    pub mod fmi;
}

use support::fmi::*;

/// The cut-off whose 8th-order Butterworth, sampled every `h`, folds onto its
/// 1 % passband edge only what lies where its gain is 1 % or less, from the
/// magnitude |H| = 1/√(1 + (f/f_c)^16): f_s = f_c (g(0.99) + g(0.01)) with
/// g(a) = (1/a² − 1)^(1/16).
fn protected_cutoff(h: f64) -> f64 {
    let g = |a: f64| (1.0 / (a * a) - 1.0).powf(1.0 / 16.0);
    1.0 / (h * (g(0.99) + g(0.01)))
}

/// Statuses of `steps` steps of `h` and the log's messages about the chain.
fn run(f: &Fmu, h: f64, steps: usize) -> (Vec<i32>, Vec<(i32, String)>) {
    let from = f.env.len();
    let statuses = (0..steps).map(|k| f.step(k as f64 * h, h)).collect();
    let messages = f
        .env
        .since(from)
        .into_iter()
        .filter(|(_, _, m)| m.contains("anti-alias filters"))
        .map(|(s, _, m)| (s, m))
        .collect();
    (statuses, messages)
}

#[test]
fn a_step_longer_than_the_chain_protects_is_warned_about_once() {
    let f = Fmu::new("long_step");
    f.init();
    let (statuses, messages) = run(&f, 1e-3, 3);
    assert_eq!(statuses, [WARNING, OK, OK], "{}", f.env.dump());
    assert_eq!(messages.len(), 1, "{messages:?}");
    let (status, text) = &messages[0];
    assert_eq!(*status, WARNING);
    assert!(text.contains("measurement.cutoff = 2000 Hz"), "{text}");
    let named: f64 = text
        .split("at most ")
        .nth(1)
        .and_then(|r| r.split(" Hz").next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no cut-off named in {text}"));
    assert!((named - protected_cutoff(1e-3)).abs() < 0.06, "{named}");
    // After fmi2Reset the instance warns again.
    assert_eq!(f.reset(), OK);
    f.init();
    let (statuses, messages) = run(&f, 1e-3, 2);
    assert_eq!(statuses, [WARNING, OK]);
    assert_eq!(messages.len(), 1);
}

#[test]
fn protected_steps_and_a_chain_set_for_the_step_stay_ok() {
    let f = Fmu::new("short_step");
    f.init();
    // 1.95e-4 s is the longest step the default 2 kHz chain protects.
    assert!(protected_cutoff(1.95e-4) > 2000.0);
    let (statuses, messages) = run(&f, 1.95e-4, 5);
    assert!(statuses.iter().all(|&s| s == OK) && messages.is_empty());
    let g = Fmu::new("set_for_the_step");
    assert_eq!(g.setup(None, 0.0, None), OK);
    assert_eq!(g.enter_init(), OK);
    let cutoff = protected_cutoff(1e-3);
    assert_eq!(g.set_real(vr("measurement.cutoff"), cutoff * 0.999), OK);
    assert_eq!(g.exit_init(), OK, "{}", g.env.dump());
    let (statuses, messages) = run(&g, 1e-3, 3);
    assert!(statuses.iter().all(|&s| s == OK), "{statuses:?}");
    assert!(messages.is_empty(), "{messages:?}");
}

#[test]
fn a_port_filter_too_wide_for_the_step_is_warned_about_and_one_set_for_it_is_not() {
    let cutoff = protected_cutoff(1e-3);
    for (ports, warned) in [(2000.0, true), (cutoff * 0.999, false)] {
        let f = Fmu::new("ports_filter");
        assert_eq!(f.setup(None, 0.0, None), OK);
        assert_eq!(f.enter_init(), OK);
        assert_eq!(f.set_real(vr("measurement.cutoff"), cutoff * 0.999), OK);
        assert_eq!(f.set_real(vr("ports.cutoff"), ports), OK);
        assert_eq!(f.exit_init(), OK, "{}", f.env.dump());
        let (statuses, messages) = run(&f, 1e-3, 2);
        if warned {
            assert_eq!(statuses, [WARNING, OK], "{}", f.env.dump());
            assert!(
                messages[0].1.contains("ports.cutoff = 2000 Hz"),
                "{messages:?}"
            );
        } else {
            assert!(statuses.iter().all(|&s| s == OK), "{statuses:?}");
            assert!(messages.is_empty(), "{messages:?}");
        }
    }
}
