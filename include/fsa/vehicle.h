/**
 * @file vehicle.h
 * @brief Rigid tricycle vehicle parameters (MODEL.md "Vehicle").
 *
 * Body frame REP-103 (x forward, y left, z up), origin at the CG. Contacts
 * in body frame: front F = (a, 0, -h), rear-left RL = (-b, T/2, -h),
 * rear-right RR = (-b, -T/2, -h), with b = L - a.
 */
#ifndef FSA_VEHICLE_H
#define FSA_VEHICLE_H

#include "fsa/status.h"
#include "fsa/vecmath.h"

typedef struct fsa_vehicle {
    double mass_kg;          /**< m > 0 */
    double wheelbase_m;      /**< L > 0 */
    double track_m;          /**< rear track T > 0 */
    double cg_behind_front_m;/**< a, 0 < a < L */
    double cg_height_m;      /**< h > 0, above the contact plane */
    double ixx_kgm2, iyy_kgm2, izz_kgm2; /**< principal inertias >= 0 */
    double mu_x, mu_y;       /**< friction, longitudinal / lateral, >= 0 */
    double v_max_mps;        /**< top speed > 0 */
} fsa_vehicle;

/** Contact indices. */
enum { FSA_WHEEL_F = 0, FSA_WHEEL_RL = 1, FSA_WHEEL_RR = 2, FSA_WHEELS = 3 };

/** The default vehicle of MODEL.md (300 kg, L 1.6, T 1.2, a 0.8, h 0.6, ...). */
fsa_vehicle fsa_vehicle_default(void);

/** Bounds of every parameter (SI): positive ones lie in
 *  [FSA_VEH_PARAM_MIN, FSA_VEH_PARAM_MAX], non-negative ones (inertias,
 *  friction) in [0, FSA_VEH_PARAM_MAX]. Far beyond any vehicle, and tight
 *  enough that squares, products and quotients of parameters (v_max^2,
 *  m g h, 1/h) stay finite in double: fuzz_eval found v_max = 1e200 giving
 *  an infinite FSA box. */
#define FSA_VEH_PARAM_MIN 1e-9
#define FSA_VEH_PARAM_MAX 1e9

/**
 * Check that every parameter is finite, within the bounds above, and
 * physically meaningful.
 * @return FSA_OK or the first failing FSA_E_VEH_* code (FSA_E_ARG for NULL).
 */
fsa_status fsa_vehicle_validate(const fsa_vehicle *v);

/** Body-frame offset of contact w (FSA_WHEEL_*) from the CG, m. */
fsa_vec3 fsa_vehicle_contact_body(const fsa_vehicle *v, int w);

#endif /* FSA_VEHICLE_H */
