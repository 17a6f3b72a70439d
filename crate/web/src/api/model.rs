//! `pumaModel(q, qd?)`: the model at one configuration, for scripts and tests.

use super::convert::{js_error, numbers, read_array, row_major, set};
use js_sys::Object;
use puma_core::error::check_range;
use puma_core::math::Joints;
use puma_core::model::closed_form;
use puma_core::model::kinematics::Kinematics;
use puma_core::model::puma560::ROTOR_INERTIA;
use puma_core::model::singularity_functions::SingularityFunctions;
use puma_core::sim::MAX_RATE;
use wasm_bindgen::prelude::*;

/// The PUMA 560 model at joint angles `q` \[rad\] and rates `qd` \[rad/s\] (default zeros): positions,
/// rotation, Jacobians, A, rotor inertia, G, b and the singularity functions (`spec/js-api.md`).
///
/// A, G and b come from the closed forms the lab's servo tick uses (`closed_form.rs`, equal to the RNEA and
/// CRBA of `dynamics.rs` to 1e-12, which the shipped modules leave out); b is (b + G)(q, q̇) − (b + G)(q, 0),
/// so that it is exactly zero at q̇ = 0.
///
/// Each rate must lie within ±`MAX_RATE` (100 rad/s, the rate the simulation takes as divergence; the
/// PUMA's own maximum is about 4 rad/s), where b, quadratic in `qd`, stays far from overflow.
#[wasm_bindgen(js_name = pumaModel)]
pub fn puma_model(q: JsValue, qd: JsValue) -> Result<Object, JsError> {
    let q = Joints::from(read_array::<6>("q", &q).map_err(|e| js_error("pumaModel", &e))?);
    let qd = if qd.is_undefined() {
        Joints::zeros()
    } else {
        Joints::from(read_array::<6>("qd", &qd).map_err(|e| js_error("pumaModel", &e))?)
    };
    for (i, &rate) in qd.iter().enumerate() {
        check_range("qd", Some(i), rate, -MAX_RATE, MAX_RATE).map_err(|e| js_error("pumaModel", &e))?;
    }
    let kin = Kinematics::new(&q);
    let (sin_q, cos_q) = (&kin.sin_q, &kin.cos_q);
    let at_rest = closed_form::coriolis_and_gravity(sin_q, cos_q, &Joints::zeros());
    let coriolis = closed_form::coriolis_and_gravity(sin_q, cos_q, &qd) - at_rest;
    let functions = SingularityFunctions::new(&q);
    let out = Object::new();
    set(&out, "wristPosition", &numbers(kin.p_wrist_in_base().iter()));
    set(&out, "flangePosition", &numbers(kin.base_from_flange().translation.iter()));
    set(&out, "rotation", &row_major(&kin.base_from_wrist_rotation()));
    set(&out, "jacobian", &row_major(&kin.jacobian()));
    set(&out, "flangeJacobian", &row_major(&kin.flange_jacobian()));
    set(&out, "massMatrix", &row_major(&closed_form::mass_matrix(sin_q, cos_q)));
    set(&out, "rotorInertia", &numbers(ROTOR_INERTIA.iter()));
    set(&out, "gravity", &numbers(closed_form::gravity_torque(sin_q, cos_q).iter()));
    set(&out, "coriolis", &numbers(coriolis.iter()));
    let singular = Object::new();
    set(&singular, "head", &functions.head.into());
    set(&singular, "elbow", &functions.elbow.into());
    set(&singular, "wrist", &functions.wrist.into());
    set(&out, "singularityFunctions", &singular);
    set(&out, "jacobianDeterminant", &kin.jacobian().determinant().into());
    Ok(out)
}
