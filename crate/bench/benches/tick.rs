//! Native time per servo tick (model + controller + integration) for `float`, `jgoto`, `goto` and `goto`
//! inside all three locks (the singular law), measured by criterion, each also as `NAME-reference` on the
//! general algorithms the closed forms replaced (`Algorithms::Reference`: RNEA, CRBA, nalgebra's 6×6
//! factorisations); `cargo xtask bench` reads the medians and sets them beside the wasm figures.

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use criterion::{BenchmarkId, Criterion, Throughput};
    use puma_core::control::modes::Mode;
    use puma_core::model::tick::Algorithms;
    use puma_core::{Joints, Lab, Settings, Vec3};
    use std::time::Duration;

    /// Ticks per measured iteration (one simulated second would be 1000).
    pub const TICKS: u32 = 100;

    /// A lab moving toward its goal in `mode`; `goto-singular` is `goto` from the ready pose (all three
    /// locks, the singular law), the others start far from every singularity.
    /// A `NAME-reference` case runs on the reference algorithms.
    fn lab(name: &str) -> Lab {
        let mut lab = Lab::new(Settings::default()).expect("defaults are valid");
        let (name, algorithms) = match name.strip_suffix("-reference") {
            Some(name) => (name, Algorithms::Reference),
            None => (name, Algorithms::ClosedForm),
        };
        lab.set_algorithms(algorithms);
        if name == "goto-singular" {
            lab.load_preset("ready-all-three").expect("known preset");
            return lab;
        }
        lab.reset(Some(Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2))).expect("within limits");
        lab.set_mode(Mode::from_name(name).expect("a mode"));
        lab.set_joint_goal(Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55)).expect("valid");
        lab.set_goal(Vec3::new(0.45, 0.05, 0.55), None).expect("valid");
        lab
    }

    pub fn ticks(c: &mut Criterion) {
        let mut group = c.benchmark_group("tick");
        group.throughput(Throughput::Elements(u64::from(TICKS)));
        group.measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
        for name in ["float", "jgoto", "goto", "goto-singular"]
            .into_iter()
            .flat_map(|m| [m.to_string(), format!("{m}-reference")])
        {
            let name = name.as_str();
            group.bench_with_input(BenchmarkId::from_parameter(name), &name, |b, &name| {
                let mut l = lab(name);
                let mut done = 0;
                b.iter(|| {
                    // Restart the motion every few hundred iterations so the arm is moving, not resting.
                    if done % 20 == 0 {
                        l = lab(name);
                    }
                    done += 1;
                    l.step(TICKS).expect("valid")
                });
            });
        }
        group.finish();
    }
}

#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_group!(benches, native::ticks);
#[cfg(not(target_arch = "wasm32"))]
criterion::criterion_main!(benches);

#[cfg(target_arch = "wasm32")]
fn main() {}
