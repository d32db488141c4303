/**
 * @file status.h
 * @brief Return codes shared by every fsa function.
 *
 * Every fallible function returns an fsa_status: FSA_OK (0) or a negative
 * code saying what was wrong. Nothing in the core aborts or prints.
 */
#ifndef FSA_STATUS_H
#define FSA_STATUS_H

typedef enum fsa_status {
    FSA_OK = 0,
    FSA_E_ARG = -1,          /**< null pointer, bad count, non-finite input */
    FSA_E_CAPACITY = -2,     /**< caller's buffer or a compile-time bound too small */
    FSA_E_UNKNOWN_TERRAIN = -3, /**< query off the map or touching an unknown cell */
    FSA_E_NO_CONVERGENCE = -4,  /**< pose solve hit FSA_POSE_MAX_ITER */
    FSA_E_DEGENERATE = -5,   /**< rank-deficient plane or degenerate geometry */
    FSA_E_NO_NEIGHBOUR = -6, /**< a path point's pose is known but a neighbour's,
                                  needed for its finite differences, is not */
    FSA_E_VEH_MASS = -10,    /**< mass not finite and > 0 */
    FSA_E_VEH_GEOMETRY = -11,/**< wheelbase, track or CG height not finite and > 0,
                                  or wheel radius not in [0, CG height) */
    FSA_E_VEH_CG = -12,      /**< CG not strictly between front and rear axles */
    FSA_E_VEH_INERTIA = -13, /**< an inertia negative or not finite */
    FSA_E_VEH_FRICTION = -14,/**< a friction coefficient negative or not finite */
    FSA_E_VEH_SPEED = -15,   /**< v_max not finite and > 0 */
    FSA_E_VEH_MODEL = -16    /**< model choice unknown or out of range (vehicle.h) */
} fsa_status;

/** Short English name of a status ("ok", "unknown terrain", ...). Never NULL. */
const char *fsa_status_str(fsa_status st);

#endif /* FSA_STATUS_H */
