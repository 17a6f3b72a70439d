//! Pins the model to the sanity table of `spec/puma560-model.md` (an independent implementation's values).

mod common;

use common::{assert_close, dual_test};
use puma_core::model::dynamics::{coriolis_torque, gravity_torque, mass_matrix};
use puma_core::model::puma560::ready_pose;
use puma_core::{Joints, Kinematics};

struct Row {
    name: &'static str,
    q: Joints,
    wrist: [f64; 3],
    gravity: [f64; 6],
    diag_a: [f64; 6],
    a23: f64,
    coriolis: [f64; 6],
    det_j: f64,
}

fn rows() -> [Row; 3] {
    [
        Row {
            name: "q = 0",
            q: Joints::zeros(),
            wrist: [0.4115, 0.1501, 0.4331],
            gravity: [0.0, -36.985809, 0.248929, 0.0, 0.0, 0.0],
            diag_a: [3.133208, 2.062442, 0.336242, 0.00164, 0.000642, 0.00004],
            a23: 0.32528514,
            coriolis: [0.077415, -0.144604, -0.150411, 0.0, -0.000495, 0.0],
            det_j: 0.0,
        },
        Row {
            name: "ready",
            q: ready_pose(),
            wrist: [-0.0203, 0.1501, 0.8649],
            gravity: [0.0, -0.775235, 0.248929, 0.0, 0.0, 0.0],
            diag_a: [1.553261, 2.831089, 0.336242, 0.00164, 0.000642, 0.00004],
            a23: 0.70960873,
            coriolis: [0.006357, 0.00199, 0.000916, 0.0, 0.000015, 0.0],
            det_j: 0.0,
        },
        Row {
            name: "sample",
            q: Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2),
            wrist: [0.386306, 0.276616, 0.716571],
            gravity: [0.0, -29.73303, -3.056648, -0.003398, 0.009379, 0.0],
            diag_a: [2.562523, 2.770783, 0.335679, 0.001724, 0.000642, 0.00004],
            a23: 0.67917394,
            coriolis: [-0.312463, -0.331978, -0.109182, 0.000139, -0.000713, 0.0],
            det_j: -0.0220525,
        },
    ]
}

/// The table's rates for b.
fn table_qd() -> Joints {
    Joints::new(0.5, -0.4, 0.3, -0.2, 0.6, -0.1)
}

/// Half a unit in the last printed place of each table entry (6 decimals, 8 for A[2,3], 7 for det J).
const TABLE_TOL: f64 = 5.1e-7;

#[dual_test]
fn wrist_centre_matches_table() {
    for row in rows() {
        let p = Kinematics::new(&row.q).p_wrist_in_base();
        for i in 0..3 {
            assert_close(p[i], row.wrist[i], TABLE_TOL, &format!("{}: wrist[{i}]", row.name));
        }
    }
}

#[dual_test]
fn gravity_matches_table() {
    for row in rows() {
        let g = gravity_torque(&Kinematics::new(&row.q));
        for i in 0..6 {
            assert_close(g[i], row.gravity[i], TABLE_TOL, &format!("{}: G[{i}]", row.name));
        }
    }
}

#[dual_test]
fn mass_matrix_matches_table() {
    for row in rows() {
        let a = mass_matrix(&Kinematics::new(&row.q));
        for i in 0..6 {
            assert_close(a[(i, i)], row.diag_a[i], TABLE_TOL, &format!("{}: A[{i},{i}]", row.name));
        }
        assert_close(a[(1, 2)], row.a23, 5.1e-9, &format!("{}: A[2,3] (1-based)", row.name));
    }
}

#[dual_test]
fn coriolis_matches_table() {
    for row in rows() {
        let b = coriolis_torque(&Kinematics::new(&row.q), &table_qd());
        for i in 0..6 {
            assert_close(b[i], row.coriolis[i], TABLE_TOL, &format!("{}: b[{i}]", row.name));
        }
    }
}

#[dual_test]
fn jacobian_determinant_matches_table() {
    for row in rows() {
        let det = Kinematics::new(&row.q).jacobian().determinant();
        assert_close(det, row.det_j, 5.1e-8, &format!("{}: det J", row.name));
    }
}
