// The two FSA models' predictions for the tip and slide scenes of
// fsa-bumpsim (tools/bumpsim.h): the quasi-3D model (fsa_eval_point,
// include/fsa/fsa.h) and the exact 3-D one (fsa_x3_eval,
// include/fsa/exact3d.h, with the circumscribed 4-sided pyramid: the
// per-wheel friction box of the simulation). Each path point is written
// down analytically (as tests/test_exact3d.c does), so the predictions
// carry no path-sampling error. Links the fsa core; the simulator does not.
#ifndef FSA_TOOLS_SCENE_MODELS_H
#define FSA_TOOLS_SCENE_MODELS_H

#include "bumpsim.h"

extern "C" {
#include "fsa/vehicle.h"
}

namespace scene_models {

// The simulator's vehicle for the core (each reads data/vehicle.ini its
// own way; the parameters are the same).
fsa_vehicle core_vehicle(const bumpsim::Vehicle &v);

struct Prediction {
    double quasi3d = 0.0;    // quasi-3D model
    double exact3d = 0.0;    // exact 3-D model, heading along the CG path (the FSA's pose)
    double exact3d_sim = 0.0;  // exact 3-D model at the simulation's heading
    bool ok = false;         // every evaluation returned FSA_OK and converged
};

// Level circle of CG radius rho_m, turning left: v_const (m/s), the
// highest speed at sdd = 0. exact3d_sim: the body heading turned
// heading_offset_rad to the right of the CG's tangent (the kinematic
// tricycle's CG side slip, asin(b / rho)).
Prediction circle_v_const(const fsa_vehicle &v, double rho_m, double heading_offset_rad);

// Straight along the contour of a side slope slope_rad (the ground rising
// to the left), heading along the tangent (exact3d_sim = exact3d), m/s^2:
// the highest braking deceleration (-sdd_min) and acceleration (sdd_max)
// at speed v_mps, and the static stability margin SSM (eq. 47).
struct SlopePrediction {
    Prediction braking, accelerating, ssm;
};
SlopePrediction slope_limits(const fsa_vehicle &v, double slope_rad, double v_mps);

}  // namespace scene_models

#endif
