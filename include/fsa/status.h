/**
 * @file status.h
 * @brief Return codes shared by every fsa function.
 *
 * Every fallible function returns an fsa_status: FSA_OK (0) or a negative
 * code saying what was wrong. Nothing in the core aborts or prints. What a
 * successful call found is a result, not an error: it goes to an output
 * with its own non-negative enum (an LP infeasible or out of steps:
 * fsa_lp_result, lp.h; a cap frame saturated or replaced by a STOP frame:
 * fsa_capframe_encoding, capframe.h). Predicates return 1 or 0 and say so.
 *
 * How the headers document a function: its arguments' units and ranges;
 * its errors (the codes it returns, or for a function without a status
 * what it returns on bad input, and what it leaves in its outputs); and
 * its cost: the time complexity and, where one was measured, the median
 * from fsa-bench on the machine of README "Figures and sizes" (x86-64
 * Xeon, gcc 12.2, core at -O3 -fno-math-errno; medians of 31 runs).
 * Stack depths per function on Cortex-M7: make cross. A pointer argument
 * documented as "not checked" must be valid: passing NULL there is the
 * caller's bug (the pure value helpers of vecmath.h, the codec's data).
 */
#ifndef FSA_STATUS_H
#define FSA_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum fsa_status {
    FSA_OK = 0,
    FSA_E_ARG = -1,          /**< null pointer, bad count, non-finite input */
    FSA_E_CAPACITY = -2,     /**< caller's buffer or a compile-time bound too small */
    FSA_E_UNKNOWN_TERRAIN = -3, /**< query off the map or touching an unknown cell */
    FSA_E_NO_CONVERGENCE = -4,  /**< pose solve hit FSA_POSE_MAX_ITER */
    FSA_E_DEGENERATE = -5,   /**< rank-deficient plane or degenerate geometry */
    FSA_E_NO_NEIGHBOUR = -6, /**< a path point's pose is known but a neighbour's,
                                  needed for its finite differences, is not */
    FSA_E_ABI = -7,          /**< the caller was built with other FSA_* knobs or struct
                                  sizes than the library (config.h): nothing was touched */
    FSA_E_LATTICE = -8,      /**< a tile's origin or cell size is not on the map's lattice
                                  (fsa_terrain_ingest, fsa_governor_init) */
    FSA_E_VEH_MASS = -10,    /**< mass not finite and > 0 */
    FSA_E_VEH_GEOMETRY = -11,/**< wheelbase, track or CG height not finite and > 0,
                                  or wheel radius not in [0, CG height) */
    FSA_E_VEH_CG = -12,      /**< CG not strictly between front and rear axles */
    FSA_E_VEH_INERTIA = -13, /**< an inertia negative or not finite */
    FSA_E_VEH_FRICTION = -14,/**< a friction coefficient negative or not finite */
    FSA_E_VEH_SPEED = -15,   /**< v_max not finite and > 0 */
    FSA_E_VEH_MODEL = -16,   /**< model choice unknown or out of range (vehicle.h) */
    FSA_E_VEH_RESERVE = -17, /**< load reserve not in [0, 0.5] (vehicle.h) */
    /* A received cap frame that is not what a sender writes (capframe.h,
     * e2e.h): fsa_capframe_decode's and the receiver's verdicts. */
    FSA_E_CRC = -20,         /**< frame CRC mismatch (corruption or another data ID) */
    FSA_E_COUNTER = -21,     /**< alive counter 15, which no sender writes */
    FSA_E_CONTENT = -22,     /**< CRC good but the contents inconsistent (a STOP frame
                                  with cap > 0, sdd_min > sdd_max, reason 15 without STOP) */
    FSA_E_DLC = -23          /**< a frame of another length than the cap frame's 8 bytes */
} fsa_status;

/** Short English name of a status ("ok", "unknown terrain", ...). Never
 *  NULL: a value outside the enum gives "unknown status". O(1). */
const char *fsa_status_str(fsa_status st);

#ifdef __cplusplus
}
#endif

#endif /* FSA_STATUS_H */
