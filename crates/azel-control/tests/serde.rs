//! With the `serde` feature the gain structs round-trip through JSON, the Ki
//! table is a plain list of `{ speed_rad_s, ki_per_s }` points validated on the
//! way in, and unknown fields are refused (`deny_unknown_fields`).
#![cfg(feature = "serde")]

mod common;
use azel_control::{CascadeGains, KiSchedule, PlatformConfig};

#[test]
fn gains_round_trip_and_the_table_is_a_list() {
    let cfg = common::platform_config(true);
    let json = serde_json::to_string(&cfg).unwrap();
    let back: PlatformConfig<f64> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, cfg);
    let t = serde_json::to_value(common::ki_schedule()).unwrap();
    assert_eq!(
        t,
        serde_json::json!([
            { "speed_rad_s": 0.0, "ki_per_s": 40.0 },
            { "speed_rad_s": 0.01, "ki_per_s": 20.0 },
            { "speed_rad_s": 0.05, "ki_per_s": 5.0 }
        ])
    );
}

#[test]
fn invalid_tables_and_unknown_fields_are_refused() {
    let bad =
        r#"[{ "speed_rad_s": 0.1, "ki_per_s": 1.0 }, { "speed_rad_s": 0.05, "ki_per_s": 1.0 }]"#;
    let e = serde_json::from_str::<KiSchedule<f64>>(bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("ki_schedule.speed_rad_s"), "{e}");
    let nine = format!(
        "[{}]",
        (0..9)
            .map(|i| format!(r#"{{"speed_rad_s":{i},"ki_per_s":1}}"#))
            .collect::<Vec<_>>()
            .join(",")
    );
    assert!(serde_json::from_str::<KiSchedule<f64>>(&nine).is_err());
    assert!(serde_json::from_str::<KiSchedule<f64>>("[]").is_err());
    let mut v = serde_json::to_value(common::cascade_gains()).unwrap();
    v["typo_gain"] = serde_json::json!(1.0);
    assert!(serde_json::from_value::<CascadeGains<f64>>(v).is_err());
}

/// Filter chains read and write as lists of their present stages.
#[test]
fn filter_chains_round_trip_as_lists() {
    use azel_control::{FilterChainConfig, FilterKind, PlatformFilters};
    let mut f = PlatformFilters::<f64>::default();
    f.command[1] = FilterChainConfig {
        stages: [
            Some(FilterKind::Notch {
                centre_hz: 123.3,
                depth_db: 37.6,
                width_hz: 49.3,
            }),
            None,
            None,
        ],
    };
    let text = serde_json::to_string(&f).unwrap();
    assert!(text.contains(r#""command":[[],[{"kind":"notch""#), "{text}");
    let back: PlatformFilters<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back, f);
    let four = r#"{"gyro":[[],[]],"command":[[],[{"kind":"low-pass","cutoff_hz":1,"damping":1},{"kind":"low-pass","cutoff_hz":1,"damping":1},{"kind":"low-pass","cutoff_hz":1,"damping":1},{"kind":"low-pass","cutoff_hz":1,"damping":1}]]}"#;
    assert!(serde_json::from_str::<PlatformFilters<f64>>(four).is_err());
}
