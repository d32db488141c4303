/**
 * @file fsa_daemon_config.h
 * @brief The governor daemon's configuration file (INI), shared by
 *        fsa-governor and fsa-replay.
 *
 * Sections and keys (units in the names; all but [vehicle] optional, with
 * the defaults shown by `fsa-governor --help`):
 *   [vehicle]  mass wheelbase track cg_behind_front cg_height ixx iyy izz
 *              mu_x mu_y v_max, and optionally model contacts friction
 *              friction_sides gyroscopic        (as the vehicle INI)
 *   [map]      nx ny cell_m
 *   [window]   step_m horizon_m max_points x_end_m2ps2
 *   [limits]   pose_max_age_ms terrain_max_age_ms plan_max_age_ms
 *              future_tolerance_ms max_jump_m quat_tol
 *   [control]  rate_hz actuation_latency_ms
 *   [lcm]      url pose_channel tile_channel path_channel status_channel
 *   [can]      interface id data_id period_ms candump
 *
 * Return values: README "Error conventions" (the ports' conventions in
 * one place).
 */
#ifndef FSA_DAEMON_CONFIG_H
#define FSA_DAEMON_CONFIG_H

#include "fsa_files.h"
#include "fsa_lcm_node.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fsa_daemon_config {
    fsa_lcm_node_config node;
    double rate_hz;            /**< control rate, Hz (default 50) */
    char lcm_url[256];         /**< "" = LCM's default */
    char pose_channel[64], tile_channel[64], path_channel[64], status_channel[64];
    char can_interface[32];    /**< "" = no CAN socket */
    int can_id;                /**< <= 0x7FF: 11-bit standard; 0x800..0x1FFFFFFF: 29-bit
                                    extended (default 0x3A0) */
    int can_data_id;           /**< E2E data ID (default 0x0FA5) */
    double can_period_ms;      /**< frame period (default 20) */
    char candump_path[256];    /**< "" = no candump log */
    /** [window] plan_spline: "natural" (default) or "local", read into
     *  node.gov.plan_spline (FSA_SPLINE_NATURAL / FSA_SPLINE_LOCAL). */
    char plan_spline[16];
} fsa_daemon_config;

/** Defaults for every key but [vehicle] (which gets the default vehicle,
 *  docs/model.md §Vehicle). */
fsa_daemon_config fsa_daemon_config_default(void);

/** Read and check a config file; errors name file, line and problem. */
fsa_file_status fsa_daemon_config_read(const char *path, fsa_daemon_config *cfg,
                                       fsa_file_error *err);

/** Print the keys, their units and defaults (for --help). */
void fsa_daemon_config_help(void);

#ifdef __cplusplus
}
#endif

#endif /* FSA_DAEMON_CONFIG_H */
