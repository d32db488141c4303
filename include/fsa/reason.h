/**
 * @file reason.h
 * @brief Why the governor's cap is what it is (fsa_reason) and the status
 *        flags of an update (FSA_GOV_F_*): the vocabulary shared by the
 *        governor (governor.h), the cap frame (capframe.h) and the LCM
 *        status message (ports/lcm/types/governor_status_t.lcm, whose
 *        constants the LCM port ties to these by static assertions).
 *
 * Values are wire values: they travel in the CAN frame (reason: 4 bits,
 * flags: bits 0..7) and in the LCM status; never renumber them.
 */
#ifndef FSA_REASON_H
#define FSA_REASON_H

/** Why the cap is what it is. */
typedef enum fsa_reason {
    FSA_REASON_NONE = 0,        /**< nothing binds below v_max */
    FSA_REASON_DSM = 1,         /**< a point's FSA ahead (binding_plane says which plane) */
    FSA_REASON_HORIZON = 2,     /**< stopping (or x_end) by the end of the window */
    FSA_REASON_PLAN_END = 3,    /**< stopping by the end of the planned path */
    FSA_REASON_UNKNOWN_TERRAIN = 4, /**< unknown terrain ahead (or under the vehicle) */
    FSA_REASON_STALE_TERRAIN = 5,   /**< terrain older than its limit */
    FSA_REASON_EMPTY_FSA = 6,   /**< a point where the vehicle cannot even stand */
    FSA_REASON_IMPASSABLE = 7,  /**< a point no speed profile can pass */
    FSA_REASON_STALE_POSE = 8,  /**< vehicle state older than its limit, or from the future */
    FSA_REASON_INVALID_POSE = 9,/**< vehicle state not finite */
    FSA_REASON_POSE_SOLVE = 10, /**< the pose on terrain did not converge or degenerated */
    FSA_REASON_MODEL = 11,      /**< the exact model could not compute a point's FSA (an LP
                                     hit its step limit): the window ends before it */
    FSA_REASON_CAPACITY = 12,   /**< a compile-time bound of the build (config.h: polygon
                                     vertices, half-planes, LP size) was too small for a
                                     point: the window ends before it */
    FSA_REASON_INTERNAL = 13,   /**< a step failed with a status no input should cause
                                     (FSA_E_ARG inside the update: a defect): the window
                                     ends before the point */
    FSA_REASON_LAST = FSA_REASON_INTERNAL /**< the largest reason */
} fsa_reason;

/** Status flags of an update (bit mask). */
enum {
    FSA_GOV_F_STOP = 1u << 0,      /**< cap forced to 0: cannot vouch */
    FSA_GOV_F_OVERSPEED = 1u << 1, /**< current speed above the cap: brake */
    FSA_GOV_F_TRUNCATED = 1u << 2, /**< window ended before the horizon */
    FSA_GOV_F_UNKNOWN_AHEAD = 1u << 3,
    FSA_GOV_F_STALE_TERRAIN = 1u << 4,
    FSA_GOV_F_EMPTY_AHEAD = 1u << 5,
    FSA_GOV_F_STALE_POSE = 1u << 6,
    FSA_GOV_F_PLAN = 1u << 7,      /**< a planned path was followed */
    FSA_GOV_F_REDUCED = 1u << 8,   /**< some FSA was reduced to FSA_GOV_POLY_VERTS */
    FSA_GOV_F_INEXACT = 1u << 9    /**< the exact model stopped short of convergence at some
                                        point: its inner polygon (conservative) was used */
};

#endif /* FSA_REASON_H */
