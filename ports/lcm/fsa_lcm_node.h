/**
 * @file fsa_lcm_node.h
 * @brief The governor's LCM side: validate every message before it
 *        touches the core, count rejections per reason, feed the governor,
 *        and run one control tick. Shared by the daemon (fsa-governor) and
 *        the replay (fsa-replay): only the event source and the clock
 *        differ between them.
 *
 * Guarantees for untrusted input (every field of every message):
 *  - a message that does not decode, or whose fields fail a rule below, is
 *    dropped, counted under its reason, and changes no state;
 *  - nothing non-finite reaches the core (NaN heights are "unknown");
 *  - no allocation on the message path: decoding uses fixed-size arrays in
 *    this struct.
 * Rules: pose — finite; unit quaternion within quat_tol; speed in
 * [0, 1.5 v_max]; stamp not later than now + future_tol, not older than
 * pose_max_age, not older than the last accepted pose; position jump
 * within v_max * dt + max_jump_m of the last accepted pose (unless that one
 * is itself stale). Tile — nx, ny in 1..32; resolution equal to the map's
 * (1e-9 relative); origin on the map's lattice; heights finite or NaN;
 * stamp not from the future and not older than terrain_max_age. Path —
 * n = 0 or 2..64 finite vertices, no repeated consecutive vertex; stamp not
 * from the future and not older than plan_max_age. A plan in force is
 * dropped by the first tick at which it is older than plan_max_age: a
 * planner that stopped publishing must not steer the look-ahead, so the
 * window follows the extrapolated arc again (FSA_GOV_F_PLAN clears;
 * plans_expired counts it).
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_LCM_NODE_H
#define FSA_LCM_NODE_H

#include <stdint.h>

#include "fsa/governor.h"
#include "fsa_lcm_governor_status_t.h"
#include "fsa_lcm_heightmap_tile_t.h"
#include "fsa_lcm_planned_path_t.h"
#include "fsa_lcm_pose_t.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FSA_LCM_STATUS_(name) FSA_LCM_GOVERNOR_STATUS_T_##name

/** Why a message was rejected (index into fsa_lcm_node.rejected and the
 *  status's rejected[]): the values are governor_status_t's REJ_*. */
typedef enum fsa_lcm_reject {
    FSA_REJ_DECODE = FSA_LCM_STATUS_(REJ_DECODE),         /**< does not decode as its type */
    FSA_REJ_NONFINITE = FSA_LCM_STATUS_(REJ_NONFINITE),   /**< a NaN or infinity where a number is needed */
    FSA_REJ_QUATERNION = FSA_LCM_STATUS_(REJ_QUATERNION), /**< orientation not a unit quaternion */
    FSA_REJ_FUTURE = FSA_LCM_STATUS_(REJ_FUTURE),         /**< stamped later than now + future_tol */
    FSA_REJ_TOO_OLD = FSA_LCM_STATUS_(REJ_TOO_OLD),       /**< older than its age limit (pose, terrain, plan) */
    FSA_REJ_OUT_OF_ORDER = FSA_LCM_STATUS_(REJ_OUT_OF_ORDER), /**< older than the last accepted pose */
    FSA_REJ_JUMP = FSA_LCM_STATUS_(REJ_JUMP),             /**< implausible jump in position */
    FSA_REJ_SPEED = FSA_LCM_STATUS_(REJ_SPEED),           /**< negative or implausibly high speed */
    FSA_REJ_TILE_SIZE = FSA_LCM_STATUS_(REJ_TILE_SIZE),   /**< nx or ny out of 1..32 */
    FSA_REJ_RESOLUTION = FSA_LCM_STATUS_(REJ_RESOLUTION), /**< tile resolution differs from the map's */
    FSA_REJ_LATTICE = FSA_LCM_STATUS_(REJ_LATTICE),       /**< tile origin off the map's lattice */
    FSA_REJ_PATH = FSA_LCM_STATUS_(REJ_PATH),             /**< path vertex count or repeated vertices */
    FSA_REJ_VARIANCE = FSA_LCM_STATUS_(REJ_VARIANCE),     /**< a tile cell's variance negative or infinite */
    FSA_REJ_COUNT = FSA_LCM_STATUS_(REJ_COUNT)
} fsa_lcm_reject;

/** Indices of fsa_lcm_node.accepted and the status's accepted[]. */
enum {
    FSA_ACC_POSES = FSA_LCM_STATUS_(ACC_POSES),
    FSA_ACC_TILES = FSA_LCM_STATUS_(ACC_TILES),
    FSA_ACC_PATHS = FSA_LCM_STATUS_(ACC_PATHS)
};

/** Short name of a rejection reason ("decode", "nonfinite", ...). */
const char *fsa_lcm_reject_name(int r);

/** The likely cause of rejections for reason r and what to change (the
 *  option or config key), one English sentence. Never NULL. */
const char *fsa_lcm_reject_hint(int r);

typedef struct fsa_lcm_node_config {
    fsa_governor_config gov;
    int64_t future_tol_us;  /**< default 50 000 */
    int64_t plan_max_age_us; /**< a planned path older than this is not used; default 1 000 000 */
    double quat_tol;        /**< | |q| - 1 | allowed; default 1e-3 */
    double max_jump_m;      /**< beyond v_max * dt; default 2.0 */
} fsa_lcm_node_config;

typedef struct fsa_lcm_node {
    fsa_lcm_node_config cfg;
    int map_ready;                 /**< map set up (on the first valid message) */
    int have_pose;
    fsa_vehicle_state state;       /**< last accepted pose */
    int64_t terrain_utime;         /**< newest accepted tile */
    int64_t plan_utime;            /**< stamp of the plan in force (if gov.has_plan) */
    uint32_t plans_expired;        /**< plans dropped at a tick for age */
    uint32_t rejected[FSA_REJ_COUNT];
    uint32_t accepted[3];          /**< index FSA_ACC_*: poses, tiles, paths */
    uint32_t rejected_kind[3];     /**< rejected messages per fsa_lcm_kind */
    uint8_t last_reject[3];        /**< per fsa_lcm_kind: reason of its last rejection */
    fsa_lcm_heightmap_tile_t tile; /**< decode buffer (no allocation) */
    fsa_lcm_planned_path_t path;   /**< decode buffer */
    fsa_governor gov;
} fsa_lcm_node;

/** Which message a channel carries (also the index of accepted[]). */
typedef enum fsa_lcm_kind { FSA_LCM_POSE, FSA_LCM_TILE, FSA_LCM_PATH } fsa_lcm_kind;

/** "pose", "tile" or "path". */
const char *fsa_lcm_kind_name(fsa_lcm_kind k);

/** Defaults: fsa_governor_config_default() and the values above. */
fsa_lcm_node_config fsa_lcm_node_config_default(void);

/** Set up; the map is placed on the first valid pose or tile. A macro, as
 *  fsa_governor_init (the node holds a governor): FSA_E_ABI, before writing
 *  to n, for a caller built with other FSA_* knobs than the port library;
 *  FSA_E_ARG or the governor's config errors otherwise. */
#define fsa_lcm_node_init(n, cfg)                                                             \
    fsa_lcm_node_init_abi((n), sizeof(fsa_lcm_node), FSA_BUILD_SIGNATURE, (cfg))
/** fsa_lcm_node_init with the caller's struct size, bytes, and signature. */
fsa_status fsa_lcm_node_init_abi(fsa_lcm_node *n, size_t size, uint32_t signature,
                                 const fsa_lcm_node_config *cfg);

/**
 * Validate and apply one encoded message of the given kind at time now_us.
 * @return -1 if rejected (the reason counted), 0 if accepted.
 */
int fsa_lcm_node_handle(fsa_lcm_node *n, fsa_lcm_kind kind, const void *data, int len,
                        int64_t now_us);

/** One control cycle at now_us: the governor's verdict (cap 0 with a
 *  reason if there is no valid pose yet). */
void fsa_lcm_node_tick(fsa_lcm_node *n, int64_t now_us, fsa_governor_output *out);

/** Fill the status message of a tick. */
void fsa_lcm_node_status(const fsa_lcm_node *n, const fsa_governor_output *out, int64_t now_us,
                         fsa_lcm_governor_status_t *msg);

#ifdef __cplusplus
}
#endif

#endif /* FSA_LCM_NODE_H */
