/**
 * @file vehicle.h
 * @brief Rigid tricycle vehicle parameters (docs/model.md §Vehicle).
 *
 * Body frame REP-103 (x forward, y left, z up), origin at the CG. Contacts
 * in body frame: front F = (a, 0, -h), rear-left RL = (-b, T/2, -h),
 * rear-right RR = (-b, -T/2, -h), with b = L - a. With a wheel radius
 * r > 0 these are the wheel centres raised by r: (., ., -(h - r)).
 */
#ifndef FSA_VEHICLE_H
#define FSA_VEHICLE_H

#include <stdint.h>
#include "fsa/status.h"
#include "fsa/vecmath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which FSA model the vehicle is analysed with. */
typedef enum fsa_model_kind {
    FSA_MODEL_QUASI3D = 0, /**< the paper's three planes (fsa.h) */
    FSA_MODEL_EXACT3D = 1  /**< the six Newton-Euler equations with every contact (exact3d.h) */
} fsa_model_kind;

/** Contact sets of the exact model. */
typedef enum fsa_contact_set {
    FSA_CONTACTS_TRICYCLE = 0, /**< F, RL, RR (the quasi-3D model's only set) */
    FSA_CONTACTS_FOUR = 1      /**< four wheels, the front pair at +-T/2 (exact3d.h) */
} fsa_contact_set;

/** Friction linearisation of the exact model (exact3d.h). */
typedef enum fsa_x3_pyramid {
    FSA_X3_CIRCUMSCRIBED = 0, /**< contains the cone (the paper's for sides = 4) */
    FSA_X3_INSCRIBED = 1      /**< inside the cone: conservative */
} fsa_x3_pyramid;

/** The vehicle's state as the governor sees it (world frame, SI). */
typedef struct fsa_vehicle_state {
    int64_t stamp_us;     /**< time of the measurement, us */
    double x_m, y_m;      /**< CG ground track, m */
    double psi_rad;       /**< heading, rad (x axis = 0, counter-clockwise) */
    double speed_mps;     /**< path speed, m/s, >= 0 */
    double yaw_rate_rps;  /**< rad/s, counter-clockwise positive */
} fsa_vehicle_state;

/** Most sides of a friction pyramid. */
#define FSA_X3_MAX_SIDES 8

/** The model choice of a vehicle. A zeroed struct is the quasi-3D model;
 *  the other fields matter to FSA_MODEL_EXACT3D only. */
typedef struct fsa_vehicle_model {
    fsa_model_kind kind;
    fsa_contact_set contacts;  /**< EXACT3D; QUASI3D needs TRICYCLE */
    fsa_x3_pyramid friction;   /**< EXACT3D: pyramid circumscribed or inscribed */
    int friction_sides;        /**< EXACT3D: 3 .. FSA_X3_MAX_SIDES (4 or 8 usual) */
    int gyroscopic;            /**< EXACT3D: 1 adds w x I w (exact3d.h), else 0 */
} fsa_vehicle_model;

typedef struct fsa_vehicle {
    double mass_kg;          /**< m > 0 */
    double wheelbase_m;      /**< L > 0 */
    double track_m;          /**< rear track T > 0 */
    double cg_behind_front_m;/**< a, 0 < a < L */
    double cg_height_m;      /**< h > 0, above the contact plane */
    double ixx_kgm2, iyy_kgm2, izz_kgm2; /**< principal inertias > 0 */
    double mu_x, mu_y;       /**< friction, longitudinal / lateral, >= 0 */
    double v_max_mps;        /**< top speed > 0 */
    /** Wheel radius r, m, 0 <= r < h (0: point contacts, the paper's
     *  model). Each wheel is a ball of radius r whose centre follows the
     *  terrain dilated by it (fsa/wheel.h; docs/model.md §Wheels); the
     *  body offsets of the wheel centres are those of the contacts raised
     *  by r, so the CG is h - r above the centres' plane (h above level
     *  ground, as for r = 0). */
    double wheel_radius_m;
    /** Load reserve eta, in [0, FSA_LOAD_RESERVE_MAX] (0: none, the
     *  paper's model): every contact keeps the normal force eta times its
     *  static share of m g0 on level ground (fsa_vehicle_reserve_n) and
     *  only the rest carries friction (docs/model.md §Load reserve). */
    double load_reserve;
    fsa_vehicle_model model; /**< the FSA model (zeroed: quasi-3D) */
} fsa_vehicle;

/** Contact indices. */
enum { FSA_WHEEL_F = 0, FSA_WHEEL_RL = 1, FSA_WHEEL_RR = 2, FSA_WHEELS = 3 };

/** The default vehicle of docs/model.md §Vehicle (300 kg, L 1.6, T 1.2, a 0.8, h 0.6, ...),
 *  quasi-3D model; its exact-model fields hold that model's defaults
 *  (tricycle, inscribed 8-sided pyramids, no gyroscopic term). Valid
 *  (fsa_vehicle_validate); no errors; O(1). */
fsa_vehicle fsa_vehicle_default(void);

/** Largest load reserve (fsa_vehicle.load_reserve). */
#define FSA_LOAD_RESERVE_MAX 0.5

/** Bounds of every parameter (SI): positive ones (mass, geometry,
 *  inertias, v_max) lie in [FSA_VEH_PARAM_MIN, FSA_VEH_PARAM_MAX] (a point
 *  mass, docs/model.md's Izz = 0, is the inertia FSA_VEH_PARAM_MIN), the
 *  friction coefficients in [0, FSA_VEH_PARAM_MAX]. Far beyond any
 *  vehicle, and tight enough that squares, products and quotients of
 *  parameters (v_max^2, m g h, 1/h) stay finite in double: fuzz_eval found
 *  v_max = 1e200 giving an infinite FSA box. */
#define FSA_VEH_PARAM_MIN 1e-9
#define FSA_VEH_PARAM_MAX 1e9

/**
 * Check that every parameter is finite, within the bounds above, and
 * physically meaningful (the wheel radius: 0 <= r < h, else
 * FSA_E_VEH_GEOMETRY; the load reserve in [0, FSA_LOAD_RESERVE_MAX], else
 * FSA_E_VEH_RESERVE), and that the model choice is one the core has
 * (FSA_E_VEH_MODEL: an unknown kind, QUASI3D with four contacts, or an
 * EXACT3D field out of range).
 * @return FSA_OK or the first failing FSA_E_VEH_* code (FSA_E_ARG for NULL).
 * Cost: O(1), a few dozen comparisons; every evaluation that takes a
 * vehicle calls it.
 */
fsa_status fsa_vehicle_validate(const fsa_vehicle *v);

/** Body-frame offset of contact w (FSA_WHEEL_*) from the CG on level
 *  ground, m: (., ., -h), whatever the wheel radius (vehicle.h's contact
 *  positions). v is not checked (must be valid); a w other than F or RL
 *  gives RR's offset. No errors; O(1). */
fsa_vec3 fsa_vehicle_contact_body(const fsa_vehicle *v, int w);

/** Body-frame offset of wheel w's centre from the CG, m: the contact's
 *  raised by the wheel radius, (., ., -(h - r)) (for r = 0 the contact's,
 *  bit for bit). */
fsa_vec3 fsa_vehicle_centre_body(const fsa_vehicle *v, int w);

/** The reserved normal force of one contact, N
 *  (docs/model.md §Load reserve): load_reserve * share * m * g0, share the contact's static
 *  fraction of the weight on level ground (b/L front and a/L rear for the
 *  tricycle's axles; a rear wheel a/(2L); docs/model.md §Vehicle). v is not checked
 *  (must be valid); share in [0, 1]. 0 when load_reserve is 0. No
 *  errors; O(1). */
double fsa_vehicle_reserve_n(const fsa_vehicle *v, double share);

/** Static fraction of the weight on level ground of contact w of a set of
 *  n_contacts (FSA_WHEELS: F b/L, RL and RR a/(2L); FSA_X3_WHEELS4 = 4:
 *  FL and FR b/(2L), RL and RR a/(2L)), the shares bumpsim's
 *  static_normal uses. v valid; no errors; O(1). */
double fsa_vehicle_static_share(const fsa_vehicle *v, int n_contacts, int w);

#ifdef __cplusplus
}
#endif

#endif /* FSA_VEHICLE_H */
