//! Shareable state: the settings that differ from the defaults, the mode, the goal and the preset, as a URL
//! hash (`#mode=goto&preset=ready-all-three&kpOp=300`), and back. That link restarts the scenario; a
//! *moment* link (`encode_moment`) adds the arm's state (`q`, `dq`, `t`, exactly) and restores what was on
//! screen when it was shared. Decoding never fails as a whole: each
//! entry that is unknown, malformed or out of range is dropped with a reason, and its default kept.

use crate::control::Pose;
use crate::control::modes::Mode;
use crate::error::{check_goal_position, check_joint_goal, unit_quaternion};
use crate::lab::Lab;
use crate::math::{Joints, Vec3};
use crate::settings::{Access, FIELDS, Settings, field};
use nalgebra::UnitQuaternion;

/// What a link restores.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    pub settings: Settings,
    pub mode: Option<Mode>,
    pub preset: Option<&'static str>,
    pub goal: Option<Pose>,
    pub joint_goal: Option<Joints>,
    /// Whether the A/B comparison arm runs (`ab=1`).
    pub compare: bool,
    /// The arm's state at the moment of sharing (`q`, `dq` and `t`, all three or none).
    pub moment: Option<Moment>,
}

/// The arm's state at one moment: joint angles \[rad\], rates \[rad/s\] and simulated time \[s\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moment {
    pub q: Joints,
    pub dq: Joints,
    pub time: f64,
}

/// A number as text that reads back exactly (Rust prints the shortest decimal that round-trips).
fn exact(x: f64) -> String {
    format!("{x}")
}

/// Digits kept after the decimal point: 1 µm or 1 µrad, well below anything the lab resolves.
const DIGITS: i32 = 6;

/// A number as short text that reads back within 10^-DIGITS.
fn number(x: f64) -> String {
    let scale = 10f64.powi(DIGITS);
    let r = (x * scale).round() / scale;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

fn is_close(a: &Pose, b: &Pose) -> bool {
    (a.position - b.position).norm() < 1e-9 && a.orientation.angle_to(&b.orientation) < 1e-9
}

/// The link for `lab` as it is now (without the leading `#`).
pub fn encode(lab: &Lab) -> String {
    encode_in(lab, number, false)
}

/// `encode`'s link with each number written by `number` (rounded, or exact for a moment); a `moment`
/// keeps both goals whatever the mode (a hold or a joint mode on screen still shows the gizmo's goal).
fn encode_in(lab: &Lab, number: fn(f64) -> String, moment: bool) -> String {
    let list = |values: &mut dyn Iterator<Item = f64>| values.map(number).collect::<Vec<_>>().join(",");
    let mut parts = vec![format!("mode={}", lab.mode().name())];
    let preset = lab.preset().and_then(crate::presets::find);
    if let Some(p) = &preset {
        parts.push(format!("preset={}", p.name));
    }
    let s = lab.settings();
    let defaults = Settings::default();
    for f in &FIELDS {
        let text = match f.access {
            Access::Number(get, _) => (get(s) != get(&defaults)).then(|| number(get(s))),
            Access::Flag(get, _) => (get(s) != get(&defaults)).then(|| u8::from(get(s)).to_string()),
            Access::Six(get, _) => (get(s) != get(&defaults)).then(|| {
                let v = get(s);
                if v.iter().all(|x| *x == v[0]) { number(v[0]) } else { list(&mut v.iter().copied()) }
            }),
        };
        if let Some(text) = text {
            parts.push(format!("{}={text}", f.name));
        }
    }
    // The goal of the goto modes (hold modes hold where they were switched on; float has none).
    let mode = lab.mode();
    if moment || mode.seeks_joint_goal() {
        parts.push(format!("jointGoal={}", list(&mut lab.joint_goal().iter().copied())));
    }
    if (moment || mode.seeks_goal()) && preset.is_none_or(|p| !is_close(&p.goal, lab.goal())) {
        let g = lab.goal();
        parts.push(format!("goal={}", list(&mut g.position.iter().copied())));
        let q = g.orientation.quaternion();
        parts.push(format!("orientation={}", list(&mut [q.w, q.i, q.j, q.k].into_iter())));
    }
    parts.join("&")
}

/// The link for `lab` with the A/B comparison arm running (`comparing`) or not: `encode`'s, with `ab=1`
/// when it runs.
pub fn encode_with_comparison(lab: &Lab, comparing: bool) -> String {
    let link = encode(lab);
    if comparing { format!("{link}&ab=1") } else { link }
}

/// The link for `lab` at this moment: `encode_with_comparison`'s, plus the arm's state exactly
/// (`q`, `dq`, `t`), so that it opens on what is on screen now rather than at the scenario's start.
pub fn encode_moment(lab: &Lab, comparing: bool) -> String {
    let s = lab.sim_state();
    let list = |v: &Joints| v.iter().copied().map(exact).collect::<Vec<_>>().join(",");
    let ab = if comparing { "&ab=1" } else { "" };
    format!("{}{ab}&q={}&dq={}&t={}", encode_in(lab, exact, true), list(&s.q), list(&s.dq), exact(s.time))
}

/// `%XX` and `+` decoded (invalid escapes are kept as they are).
fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' if i + 2 < bytes.len() => {
                let hex = |b: u8| (b as char).to_digit(16);
                match (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                    (Some(h), Some(l)) => {
                        out.push((h * 16 + l) as u8);
                        i += 2;
                    }
                    _ => out.push(b'%'),
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn parse_numbers(value: &str) -> Result<Vec<f64>, String> {
    value
        .split(',')
        .map(|t| crate::decimal::parse_f64(t.trim()).ok_or_else(|| format!("'{t}' is not a number")))
        .collect::<Result<Vec<_>, _>>()
        .and_then(|v| match v.iter().find(|x| !x.is_finite()) {
            Some(x) => Err(format!("{x} is not a finite number")),
            None => Ok(v),
        })
}

fn parse_fixed<const N: usize>(value: &str) -> Result<[f64; N], String> {
    let v = parse_numbers(value)?;
    v.try_into().map_err(|v: Vec<f64>| format!("{} numbers given, {N} expected", v.len()))
}

/// Short, printable text of what a link held, for the notice (at most 40 characters).
fn shown(text: &str) -> String {
    let clean: String = text.chars().map(|c| if c.is_control() { '?' } else { c }).collect();
    if clean.chars().count() > 40 {
        format!("{}…", clean.chars().take(40).collect::<String>())
    } else {
        clean
    }
}

/// Applies one settings entry to `settings` and checks the result, or says why not.
fn apply_setting(settings: &mut Settings, name: &str, value: &str) -> Result<(), String> {
    let f = field(name).ok_or_else(|| "unknown name".to_string())?;
    match f.access {
        Access::Flag(_, set) => {
            *set(settings) = match value {
                "1" | "true" => true,
                "0" | "false" => false,
                _ => return Err("use 1 or 0".into()),
            }
        }
        Access::Number(..) => {
            f.set_number(settings, None, parse_fixed::<1>(value)?[0]);
        }
        Access::Six(..) => match parse_numbers(value)?.as_slice() {
            [x] => {
                f.set_number(settings, None, *x);
            }
            six @ [_, _, _, _, _, _] => {
                for (i, x) in six.iter().enumerate() {
                    f.set_number(settings, Some(i), *x);
                }
            }
            v => return Err(format!("{} numbers given, 1 or 6 expected", v.len())),
        },
    }
    settings.validate().map_err(|e| e.to_string())
}

/// What `hash` (with or without its leading `#`) restores, and a reason for each entry it could not use.
pub fn decode(hash: &str) -> (Shared, Vec<String>) {
    let hash = hash.strip_prefix('#').unwrap_or(hash);
    let mut shared = Shared {
        settings: Settings::default(),
        mode: None,
        preset: None,
        goal: None,
        joint_goal: None,
        compare: false,
        moment: None,
    };
    let (mut q, mut dq, mut time): (Option<Joints>, Option<Joints>, Option<f64>) = (None, None, None);
    let mut problems = Vec::new();
    let mut position: Option<Vec3> = None;
    let mut orientation: Option<UnitQuaternion<f64>> = None;
    for entry in hash.split('&').filter(|e| !e.is_empty()) {
        let (key, value) = entry.split_once('=').unwrap_or((entry, ""));
        let (key, value) = (percent_decode(key), percent_decode(value));
        let result: Result<(), String> = match key.as_str() {
            "mode" => Mode::from_name(&value)
                .map(|m| shared.mode = Some(m))
                .ok_or_else(|| format!("unknown mode (one of {})", Mode::names())),
            "preset" => crate::presets::find(&value)
                .map(|p| shared.preset = Some(p.name))
                .ok_or_else(|| "unknown preset".to_string()),
            "goal" => parse_fixed::<3>(&value).and_then(|p| {
                let p = Vec3::from(p);
                check_goal_position("goal", &p).map_err(|e| e.to_string())?;
                position = Some(p);
                Ok(())
            }),
            "orientation" => parse_fixed::<4>(&value).and_then(|q| {
                orientation = Some(unit_quaternion(q).map_err(|e| e.to_string())?);
                Ok(())
            }),
            "ab" => match value.as_str() {
                "1" | "true" | "0" | "false" => {
                    shared.compare = matches!(value.as_str(), "1" | "true");
                    Ok(())
                }
                _ => Err("use 1 or 0".into()),
            },
            "q" => parse_fixed::<6>(&value).and_then(|v| {
                let v = Joints::from(v);
                crate::error::check_within_limits("q", &v).map_err(|e| e.to_string())?;
                q = Some(v);
                Ok(())
            }),
            "dq" => parse_fixed::<6>(&value).and_then(|v| {
                let max = crate::sim::MAX_RATE;
                for (i, &x) in v.iter().enumerate() {
                    crate::error::check_range("dq", Some(i), x, -max, max).map_err(|e| e.to_string())?;
                }
                dq = Some(Joints::from(v));
                Ok(())
            }),
            "t" => parse_fixed::<1>(&value).and_then(|[t]| {
                crate::error::check_range("t", None, t, 0.0, 1e6).map_err(|e| e.to_string())?;
                time = Some(t);
                Ok(())
            }),
            "jointGoal" => parse_fixed::<6>(&value).and_then(|q| {
                let q = Joints::from(q);
                check_joint_goal("jointGoal", &q).map_err(|e| e.to_string())?;
                shared.joint_goal = Some(q);
                Ok(())
            }),
            name => {
                let mut next = shared.settings;
                apply_setting(&mut next, name, &value).map(|()| shared.settings = next)
            }
        };
        if let Err(reason) = result {
            problems.push(format!("{}={}: {reason}", shown(&key), shown(&value)));
        }
    }
    match (position, orientation) {
        (Some(position), orientation) => {
            shared.goal =
                Some(Pose { position, orientation: orientation.unwrap_or_else(UnitQuaternion::identity) });
            if orientation.is_none() {
                problems.push("goal: no orientation given, the identity used".into());
            }
        }
        (None, Some(_)) => problems.push("orientation: no goal position given, ignored".into()),
        (None, None) => {}
    }
    match (q, dq, time) {
        (Some(q), Some(dq), Some(time)) => shared.moment = Some(Moment { q, dq, time }),
        (None, None, None) => {}
        _ => problems.push("q, dq, t: a moment needs all three, so the scenario restarts instead".into()),
    }
    (shared, problems)
}

/// Applies what a link restores to `lab`: settings, then the preset (its start and goal), then the mode
/// and the goals. Everything in `shared` has been validated by `decode`.
pub fn apply(lab: &mut Lab, shared: &Shared) {
    let _ = lab.set_settings(shared.settings);
    if let Some(name) = shared.preset {
        let _ = lab.load_preset(name);
    }
    if let Some(mode) = shared.mode {
        lab.set_mode(mode);
    }
    if let Some(goal) = shared.goal {
        let _ = lab.set_goal_pose(goal);
    }
    if let Some(q) = shared.joint_goal {
        let _ = lab.set_joint_goal(q);
    }
    if let Some(m) = shared.moment {
        let _ = lab.restore_moment(m.q, m.dq, m.time);
    }
}
