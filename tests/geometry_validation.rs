//! One test per class of invalid gear set, each asserting its own message.

use planetary_gearbox::gear::{GearSetStiffness, PlanetaryGeometry};
use planetary_gearbox::params::{parse_config, Params};

fn error_of(config: &str) -> String {
    let p = parse_config(config).unwrap_or_else(|e| panic!("config rejected early: {e}"));
    GearSetStiffness::new(&p)
        .expect_err("must be rejected")
        .to_string()
}

fn assert_contains(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "`{part}` missing in: {msg}");
    }
}

#[test]
fn defaults_are_valid() {
    let g = PlanetaryGeometry::new(&Params::default()).unwrap();
    assert!(g.sun_planet.contact_ratio() > 1.2 && g.ring_planet.contact_ratio() > 1.2);
}

#[test]
fn inconsistent_centre_distance_says_what_would_fit() {
    let msg = error_of("ring.profile_shift = 0.5");
    assert_contains(
        &msg,
        &["centre distances disagree", "would fit (it is 0.5)"],
    );
    let suggested: f64 = msg
        .split("ring.profile_shift = ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no suggestion in: {msg}"));
    // The suggestion is right: using it builds, and it is the default's shift
    // (the one that fits with the default sun and planet) to its 6 decimals.
    let p = parse_config(&format!("ring.profile_shift = {suggested}")).unwrap();
    assert!(PlanetaryGeometry::new(&p).is_ok());
    assert!((suggested - Params::default().ring_profile_shift).abs() < 1e-6);
}

#[test]
fn undercut_is_rejected() {
    // 12 teeth at 20° need x ≥ (1.25 − 0.25) − 12 sin²20°/2 = 0.29813.
    let msg = error_of(
        "sun.teeth = 12\nsun.profile_shift = 0.0\nring.teeth = 54\nplanet.teeth = 21\nplanet.count = 3",
    );
    assert_contains(&msg, &["sun: undercut", "minimum 0.2981"]);
}

#[test]
fn pointed_teeth_are_rejected() {
    let msg = error_of("sun.profile_shift = 1.4");
    assert_contains(&msg, &["sun: pointed teeth", "tip thickness"]);
}

#[test]
fn tip_interference_is_rejected() {
    // Shifts that keep the centre distance but push the ring tip low on the planet flank.
    let msg = error_of(
        "planet.profile_shift = 0.2\nring.profile_shift = 0.2\nsun.profile_shift = 0.336038603",
    );
    assert_contains(
        &msg,
        &["ring–planet: tip interference", "planet's involute"],
    );
}

#[test]
fn contact_ratio_below_one_is_rejected() {
    // Stub teeth: addendum 0.5 m leaves too short a path of contact.
    let msg = error_of("gear.addendum_coefficient = 0.5");
    assert_contains(&msg, &["contact ratio", "is below 1"]);
}

#[test]
fn planets_that_cannot_be_equally_spaced_are_rejected() {
    let msg = error_of("planet.count = 4");
    assert_contains(
        &msg,
        &[
            "planet.count = 4",
            "cannot be equally spaced",
            "99/4",
            "counts that fit: 1, 3, 9, 11",
        ],
    );
}

#[test]
fn colliding_planets_are_rejected() {
    let msg = error_of("planet.count = 9");
    assert_contains(&msg, &["planet.count = 9", "neighbouring planets collide"]);
}

#[test]
fn clearance_violation_is_rejected() {
    let msg = error_of("gear.dedendum_coefficient = 0.8");
    assert_contains(&msg, &["reaches the", "radial clearance"]);
}

#[test]
fn bore_larger_than_root_is_rejected() {
    let msg = error_of("sun.bore_diameter = 0.09");
    assert_contains(&msg, &["sun.bore_diameter = 0.09 m", "root diameter"]);
}

#[test]
fn crack_tooth_index_is_checked() {
    let msg = error_of("crack.gear = \"sun\"\ncrack.tooth = 28");
    assert_contains(&msg, &["crack.tooth = 28", "allowed 0 to 27"]);
}

#[test]
fn out_of_range_parameter_names_the_range() {
    let e = parse_config("gear.pressure_angle = 0.1")
        .unwrap_err()
        .to_string();
    assert_contains(&e, &["gear.pressure_angle", "0.1 rad", "out of range"]);
}
