//! How far today's constant-velocity plans are from safe when flown as
//! drones fly them (issue 27's motivating figure): every leg rest to rest
//! with a trapezoidal speed profile of acceleration `A`, the same
//! departures, each leg as fast as the profile allows at the UAV's speed
//! (climbs at the vertical speed), and the exact separation of the motion
//! that is flown ([`cofre::flight::motion::closest_approach`] on
//! accelerating legs).
//!
//! `cargo run --release --example acceleration_gap [A] [SEEDS]` (default
//! 2 m/s², seeds 1..=30) on the dense instance of the issue
//! (`cofre generate --width 220 --height 220 --range 4 --safety-distance
//! 2.5 --seed S`, planned with the defaults: `optimal`, same speed,
//! deconflicted by delays and layers).

use cofre::flight::motion::Trajectory;
use cofre::flight::profile::fastest_duration;
use cofre::flight::separation::separation;
use cofre::plan::generate::{GenerateParams, generate};
use cofre::plan::pipeline::Planner;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let accel: f64 = args.first().map_or(2.0, |a| a.parse().expect("A, m/s²"));
    let seeds: u64 = args.get(1).map_or(30, |a| a.parse().expect("seeds"));
    println!(
        "| seed | UAVs | moves | planned min separation | flown with {accel} m/s² | pairs below the safety distance | slowest arrival, planned → flown |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    let (mut violating, mut worst) = (0, f64::INFINITY);
    for seed in 1..=seeds {
        let scenario = generate(&GenerateParams {
            width: 220.0,
            height: 220.0,
            sensing_range: 4.0,
            safety_distance: 2.5,
            seed,
            speed: 10.0,
            ..Default::default()
        })
        .expect("a valid scenario");
        let planned = Planner::new(&scenario).plan().expect("a plan").plan;
        let safety = scenario.safety_distance();
        let moved: std::collections::HashSet<&str> =
            planned.moves.iter().map(|m| m.uav.as_str()).collect();
        let mut planned_flights = Vec::new();
        let mut flown = Vec::new();
        let (mut planned_end, mut flown_end) = (0.0f64, 0.0f64);
        for m in &planned.moves {
            let t = m.trajectory();
            let uav = scenario
                .uavs()
                .iter()
                .find(|u| u.id == m.uav)
                .expect("a UAV");
            let speed = scenario.speed_of(uav);
            let length = t.from.distance(t.to);
            let leg = fastest_duration(length, accel, speed);
            let climb = if t.layer != 0.0 {
                fastest_duration(t.layer.abs(), accel, scenario.vertical_speed())
            } else {
                0.0
            };
            let real = Trajectory {
                climb,
                arrive: t.depart + 2.0 * climb + leg,
                accel,
                vertical_accel: accel,
                ..t
            };
            planned_end = planned_end.max(t.arrive);
            flown_end = flown_end.max(real.arrive);
            planned_flights.push(t);
            flown.push(real);
        }
        for u in scenario.uavs() {
            if !moved.contains(u.id.as_str()) {
                planned_flights.push(Trajectory::stationary(u.start()));
                flown.push(Trajectory::stationary(u.start()));
            }
        }
        let before = separation(&planned_flights, safety);
        let after = separation(&flown, safety);
        let (b, a) = (
            before.closest.map_or(f64::INFINITY, |c| c.distance),
            after.closest.map_or(f64::INFINITY, |c| c.distance),
        );
        if after.conflict_count > 0 {
            violating += 1;
        }
        worst = worst.min(a);
        println!(
            "| {seed} | {} | {} | {b:.3} m | {a:.3} m | {} | {planned_end:.1} s → {flown_end:.1} s |",
            scenario.uavs().len(),
            planned.moves.len(),
            after.conflict_count
        );
    }
    println!(
        "\n{violating} of {seeds} plans come closer than the safety distance when flown with {accel} m/s²; the closest pair flown: {worst:.3} m."
    );
}
