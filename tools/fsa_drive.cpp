// fsa-drive: the governor with a vehicle in the loop (issue 16). The rigid
// tricycle of bumpsim (ODE, bumpsim::Plant) drives along a path over a
// terrain; a simulated sensor feeds the governor tiles of the terrain
// around it; each control tick the governor's output is encoded as the
// real CAN frame (fsa_capframe_encode), delayed by the actuation latency,
// checked by the receiver (CRC, data ID, alive counter) and obeyed by a
// longitudinal controller tracking min(v_desired, cap) with accelerations
// inside the frame's interval (a lost or bad frame: hold the last good one,
// then stop on timeout), its force closed on the measured acceleration by a
// disturbance observer and commanded ahead of the actuator's lag. The governor: the library in process, or the
// daemon (--daemon fsa-governor: poses, tiles and the plan over LCM, frames
// back over candump or SocketCAN, lock-step on its sim clock); the link is
// tools/drive_link.h, the receiver the library's (fsa_capframe_rx_*).
//
// Metrics (docs/results.md "Closed loop"): FSA violations at the vehicle's
// own position for the vehicle's model and the exact one, lift-off and
// sliding in the plant, STOPs and their reasons, lap time and its ratio to
// the offline time-optimal lap (fsa_reach_profile + fsa_reach_forward over
// the whole path, same FSAs, no horizon). One summary line on stdout, one
// CSV row per control tick with --csv. Deterministic from --seed.
#include "bumpsim.h"
#include "drive_link.h"

extern "C" {
#include "fsa/capframe.h"
#include "fsa/governor.h"
#include "fsa/model.h"
#include "fsa/path.h"
#include "fsa/reach.h"
#include "fsa_files.h"
}

#if __has_include("noise.h")
extern "C" {
#include "noise.h"  // the noise branch's seeded per-cell sensor noise
}
#define FSA_DRIVE_HAVE_NOISE 1
#else
#define FSA_DRIVE_HAVE_NOISE 0
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

constexpr double kG0 = FSA_G0;
constexpr int64_t kTickUs = 20000;   // control rate 50 Hz, one frame a tick
constexpr double kTick = kTickUs * 1e-6;
constexpr double kPi = 3.14159265358979323846;

// The path trackers (--tracker).
enum { TRACK_PURSUIT = 0, TRACK_CG = 1, TRACK_COURSE = 2 };
const char *const kTrackerName[] = {"pursuit", "cg", "course"};

struct Args {
    const char *asc = nullptr, *path = nullptr, *vehicle = nullptr, *csv = nullptr;
    // --step-csv: one row per ODE step (the plant's normal forces, the
    // actuator's command and output, the steering) from --step-from s on:
    // what happens between the 20 ms ticks (a lift-off's cause).
    const char *step_csv = nullptr;
    bool step_course = false;  // --step-course: the step rows' slice along the CG's own course curvature
    double step_from = 0.0, step_to = INFINITY;
    const char *name = "drive";
    double v_desired = -1.0;     // m/s; default the vehicle's v_max
    double latency_ms = 100.0;   // plant: frame to obeying it
    double gov_latency_ms = -1.0;// governor's actuation_latency (default latency + frame period)
    double sensor_range = 20.0;  // m
    double sensor_period_ms = 100.0;
    // --sensor-gap T0,T1: the sensor publishes nothing for t in [T0, T1) s (a test of
    // the stale-terrain STOP and of the restart once tiles come again).
    double gap_from = -1.0, gap_to = -1.0;
    double noise = 0.0;          // sensor sigma, m
    // How the sensor's noise behaves from scan to scan (SensorNoise).
    int noise_model = 0;
    double drop = 0.0;           // frame loss probability
    double timeout_ms = 100.0;   // no good frame for this long: stop
    double dt = 2e-4;            // plant step, s
    double tol_u = 0.3;          // violation tolerance in sdd, m/s^2
    double tol_x = 0.02;         // ... and relative in sd^2
    double t_max = 0.0;          // s; default 3 x optimum + 10
    double actuator_ms = 30.0;   // force lag (first order) of the plant's actuator
    // ODE contact CFM: at bumpsim's 1e-9 the LCP fails under full braking
    // (841 "LCP internal error" steps and phantom lift-offs on flat ground,
    // 0 at 1e-5); softer normals, the lateral rows keep their own CFM.
    double cfm = 1e-5;
    double slip_tol = 0.02;      // m/s
    double tau = kTick;          // controller time constant, s
    // The longitudinal controller's disturbance observer (ForceObserver):
    // bandwidth, Hz (0: off, the force open loop as before).
    double dob_hz = 1.0;
    double resist_n = 0.0;       // a known resistive force added to the plant (a test), N
    // --tracker: pure pursuit (default), cg (the CG path tracker) or
    // course (the course-curvature tracker; Follower).
    int tracker = TRACK_PURSUIT;
    // --tracker course: its feedback's spatial bandwidth (1/m) and the bound
    // on the curvature the feedback adds to the path's (1/m).
    double track_w = 0.5, track_band = 0.01;
    // ... and its course-curvature observer's gain per tick (0: off).
    double track_dob = 0.0;
    bool lead = true;            // --no-lead: command the target force itself (lagged)
    bool steer_hold = false;     // --steer-hold: the steering angle a step at each tick (ablation)
    bool place_normal = false;   // --place-normal: placed by the ground's normal under the CG (ablation)
    // --heading-state: the state's speed along the body's heading and its
    // tangent the heading (before: the crab unseen; main's speed, Oracle::check).
    bool heading_state = false;
    // --crab-const: the check's three points turn their course at the
    // heading's rate (yaw rate / speed: a constant crab; before 9.9), not at
    // the CG's measured course curvature.
    bool crab_const = false;
    // --check-ds, --check-central: the check's stencil, its points ds apart
    // (m) from the vehicle forward (one-sided, point 0 differentiated), or
    // centred on it. The default 0.1 m forward reads a 0.5 m bump's pitch
    // curvature smoothed: 2.55 m/s top speed where the FSA's is 1.28
    // (docs/results.md 9.13); 0.01 m centred is within 0.3 % of it.
    double check_ds = 0.1;
    int check_central = 0;
    double cell = 0.25, horizon = 30.0;  // governor map cell and look-ahead, m
    double tile_piece = 0.0;     // in process: tiles ingested in pieces of this many cells (0: whole)
    uint64_t seed = 1;
    bool plan = true, ignore_cap = false;
    // The plant is bumpsim's tricycle: the governor (and the offline
    // optimum, and the "model" check) use the vehicle it is, the exact 3-D
    // model with tricycle contacts, unless --gov-model quasi3d asks for the
    // configured model (the quasi-3D track model tips the tricycle: on the
    // rho = 8 m circle its cap is 7.35 m/s, the tricycle tips at ~6.1).
    bool gov_quasi3d = false;
    // Controller margin (fraction): tracks (1 - margin) x the cap and uses
    // the frame's interval shrunk by that fraction towards 0. 0: rides the
    // FSA's edge, as a time-optimal tracker does.
    double margin = 0.0;
    // The governor's load reserve (fsa_vehicle.load_reserve): each wheel
    // keeps this fraction of its static load in the governor's FSAs. The
    // plant, the offline optimum and the violation checks keep the
    // vehicle file's (the physics): the reserve's price shows in the lap
    // ratio, its benefit in the lift-offs.
    double load_reserve = -1.0;  // < 0: the vehicle file's
    // The governor's tracking tolerance (path_curvature_tol, 1/m): its
    // FSAs hold for any course curving within this of the path's. The
    // plant, the offline optimum and the checks keep the path's own.
    double path_kappa_tol = 0.0;
    double hold_ms = 0.0;       // --hold-ms: the governor's hold_us (hold-robust FSAs; 0: none)
    // The link (tools/drive_link.h): in process unless --daemon.
    drive::DaemonOptions link;
};

void usage(FILE *f)
{
    std::fprintf(f,
        "usage: fsa-drive --asc TERRAIN.asc --path PATH.csv [--vehicle V.ini] [--name NAME]\n"
        "                 [--v-desired M/S] [--latency-ms MS] [--gov-latency-ms MS]\n"
        "                 [--no-plan] [--ignore-cap] [--noise SIGMA_M] [--seed N]\n"
        "                 [--noise-model map|fused|undeclared]\n"
        "                 [--sensor-range M] [--sensor-period-ms MS] [--sensor-gap T0,T1] [--drop P]\n"
        "                 [--timeout-ms MS] [--dt S] [--tol-sdd M/S2] [--tol-x REL]\n"
        "                 [--t-max S] [--actuator-ms MS] [--cfm CFM] [--slip-tol M/S]\n"
        "                 [--cell M] [--horizon M] [--tau S] [--gov-model exact3d|quasi3d]\n"
        "                 [--margin FRAC] [--load-reserve F] [--path-kappa-tol K] [--hold-ms MS]\n"
        "                 [--tile-piece CELLS] [--csv FILE]\n"
        "                 [--step-csv FILE [--step-from S] [--step-to S]]\n"
        "                 [--steer-hold] [--heading-state] [--crab-const] [--place-normal]\n"
        "                 [--step-course] [--check-ds M] [--check-central]\n"
        "                 [--dob-hz HZ] [--no-lead] [--resist-n N] [--tracker pursuit|cg|course]\n"
        "                 [--track-w W] [--track-band K] [--track-dob G]\n"
        "                 [--daemon FSA_GOVERNOR --lcm-url URL [--can-if IF]\n"
        "                  [--daemon-log FILE] [--wait-s S]]\n\n"
        "Closed loop: the ODE tricycle (bumpsim) along PATH over TERRAIN, the governor\n"
        "at 50 Hz fed by a simulated sensor (tiles within --sensor-range [20] m every\n"
        "--sensor-period-ms [100], --noise sigma per cell, seeded), its output encoded\n"
        "as the CAN cap frame, obeyed --latency-ms [100] later (frames lost with\n"
        "probability --drop, seeded; no good frame for --timeout-ms [100]: stop);\n"
        "the force follows the command with a first-order lag of --actuator-ms [30].\n"
        "The governor predicts over --gov-latency-ms (default latency + the 20 ms\n"
        "frame period + --actuator-ms; 0: no compensation). The controller tracks\n"
        "the cap with time constant --tau [0.02] s. --ignore-cap drives v_desired.\n"
        "Its force is m (a + g0 sin(pitch)) plus the resistive force a disturbance\n"
        "observer estimates from the measured acceleration and its actuator model\n"
        "(bandwidth --dob-hz [1] Hz, |estimate| <= 0.1 m g0; 0: open loop), commanded\n"
        "so that the lagged actuator reaches it by the end of the tick (--no-lead:\n"
        "the force itself). --resist-n [0]: a constant force against the motion\n"
        "added to the plant (the observer's test).\n"
        "--tracker [pursuit]: pure pursuit from the rear axle (look-ahead\n"
        "max(2, 0.6 v) m); cg: the CG path tracker (the path's curvature and the\n"
        "tricycle's crab as feed-forward, lateral and course error feedback);\n"
        "course: the CG's course curvature commanded through the kinematic tricycle,\n"
        "the path's plus sat(-W^2 e - 2 W c) bounded by K (--track-w [0.5] 1/m,\n"
        "--track-band [0.01] 1/m; e, c the lateral and course error), --track-dob [0]:\n"
        "an observer (gain G a tick) of the course's turn beyond the kinematics.\n"
        "--no-plan: the governor follows the extrapolated arc, not the path.\n"
        "The front wheel's steering moves to each tick's command over the tick\n"
        "(--steer-hold: a step each tick). The speed the governor, the controller\n"
        "and the check take is the CG's in the body's ground plane, the check's\n"
        "tangent the CG's course (--heading-state: the speed along the heading, the\n"
        "heading), its three points turning with the course's own curvature over the\n"
        "last tick (--crab-const: at the heading's rate, a constant crab), --check-ds\n"
        "[0.1] m apart from the vehicle on (--check-central: centred on it). --step-csv\n"
        "adds the loads the rigid body's motion needs with the plant's or the model's\n"
        "contacts and accelerations; --step-course: its slice along the CG's course\n"
        "curvature (10 ms). The plant starts at rest in the core's three-contact pose at the\n"
        "path's start (--place-normal: by the ground's normal under the CG, raised).\n"
        "--noise-model [map]: map: each cell's error is the same in every scan (a\n"
        "map's fixed error), its variance sigma^2 in the tile; fused: each scan measures\n"
        "every cell afresh and the sensor's map fuses the n scans of a cell (their mean,\n"
        "variance sigma^2 / n); undeclared: as map, but the tiles declare no variance.\n"
        "--gov-model [exact3d]: the governor's model; the plant is a tricycle, so by\n"
        "default the vehicle's model is the exact 3-D one with tricycle contacts;\n"
        "quasi3d keeps the vehicle file's model (a mismatch: the plant is not it).\n"
        "--margin [0]: the controller tracks (1 - FRAC) x the cap and uses the frame's\n"
        "interval shrunk by FRAC towards 0 (0: it rides the FSA's edge).\n"
        "--load-reserve [the vehicle's]: the governor's vehicle keeps F (0 .. 0.5) of each\n"
        "wheel's static load as normal force (docs/model.md, Load reserve); the plant, the\n"
        "offline optimum and the violation checks keep the vehicle file's.\n"
        "--path-kappa-tol [0]: the governor's tracking tolerance K (1/m, 0 .. 0.5,\n"
        "path_curvature_tol): its caps hold for any course curving within K of the\n"
        "path's; the plant, the offline optimum and the checks keep the path's.\n"
        "--hold-ms [0]: the governor's hold time T (ms, 0 .. 1000, [control] hold_ms):\n"
        "every FSA cut to the sdd that, held T, stays inside each FSA it reaches\n"
        "(docs/model.md, Hold-robust FSA); the offline optimum and the checks keep the\n"
        "points' own FSAs.\n"
        "--tile-piece [0]: in process, each tile is ingested in pieces of CELLS x CELLS\n"
        "(32: as the daemon receives them over LCM; 0: whole).\n"
        "--cell [0.25] and --horizon [30]: the governor's map cell and look-ahead (its\n"
        "window step is the cell; 256 points at most).\n"
        "Plant: ODE step --dt [2e-4] s, contact --cfm [1e-5], a slide is a sideways\n"
        "contact speed above --slip-tol [0.02] m/s or traction above mu_x N.\n"
        "Violation: (sdd, sd^2) outside the vehicle's own point's FSA by more than\n"
        "--tol-sdd [0.3] m/s^2 at sd^2 (1 - --tol-x [0.02]) (vehicle's model and exact).\n"
        "--daemon: the governor is that fsa-governor, started with this run's\n"
        "configuration on --clock sim (lock-step): poses, tiles (with their\n"
        "variance) and the plan published on --lcm-url, its status read there, its\n"
        "frames read from its candump output (a FIFO), or from SocketCAN interface\n"
        "--can-if; --daemon-log: its stderr; --wait-s [10]: longest wait for a tick.\n"
        "--sensor-gap T0,T1: the sensor publishes nothing for T0 <= t < T1 s.\n"
        "A plant that rolls over (its up axis over 60 deg from the ground's normal)\n"
        "ends the run there: rolled=1 in the summary.\n"
        "The summary's kerr_*: |k_course - k_path| (1/m) before the first lift-off;\n"
        "aerr_*: v^2 |k_course - k_path| (m/s^2) on the same ticks; kexc_*: the course's\n"
        "excess curvature in the path's turning direction (1/m).\n"
        "Prints one summary line; --csv writes one row per control tick; --step-csv one\n"
        "row per ODE step from --step-from [0] to --step-to [end] s (normal forces /\n"
        "static, the actuator's command and output, steering, speed, and the exact\n"
        "model's slice at the step's own state, on the true terrain: between ticks).\n"
        "Exit status: 0 ran, 1 input error or a failed link to the daemon, 2 usage error.\n");
}

bool parse(int argc, char **argv, Args *a)
{
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        auto val = [&](void) -> const char * { return i + 1 < argc ? argv[++i] : nullptr; };
        auto num = [&](double *d) {
            const char *v = val();
            char *end = nullptr;
            if (v == nullptr) return false;
            *d = std::strtod(v, &end);
            return end != v && *end == '\0' && std::isfinite(*d);
        };
        double d = 0.0;
        bool ok = true;
        if (k == "--asc") ok = (a->asc = val()) != nullptr;
        else if (k == "--path") ok = (a->path = val()) != nullptr;
        else if (k == "--vehicle") ok = (a->vehicle = val()) != nullptr;
        else if (k == "--csv") ok = (a->csv = val()) != nullptr;
        else if (k == "--step-csv") ok = (a->step_csv = val()) != nullptr;
        else if (k == "--step-course") a->step_course = true;
        else if (k == "--step-from") ok = num(&a->step_from) && a->step_from >= 0.0;
        else if (k == "--step-to") ok = num(&a->step_to) && a->step_to > 0.0;
        else if (k == "--name") ok = (a->name = val()) != nullptr;
        else if (k == "--v-desired") ok = num(&a->v_desired) && a->v_desired > 0.0;
        else if (k == "--latency-ms") ok = num(&a->latency_ms) && a->latency_ms >= 0.0;
        else if (k == "--gov-latency-ms") ok = num(&a->gov_latency_ms) && a->gov_latency_ms >= 0.0;
        else if (k == "--sensor-range") ok = num(&a->sensor_range) && a->sensor_range > 1.0;
        else if (k == "--sensor-period-ms") ok = num(&a->sensor_period_ms) && a->sensor_period_ms >= 20.0;
        else if (k == "--sensor-gap") {
            const char *v = val();
            char *end = nullptr, *end2 = nullptr;
            ok = v != nullptr;
            if (ok) {
                a->gap_from = std::strtod(v, &end);
                ok = end != v && *end == ',';
            }
            if (ok) {
                a->gap_to = std::strtod(end + 1, &end2);
                ok = end2 != end + 1 && *end2 == '\0' && std::isfinite(a->gap_from) &&
                     std::isfinite(a->gap_to) && a->gap_from >= 0.0 && a->gap_to > a->gap_from;
            }
        }
        else if (k == "--noise") ok = num(&a->noise) && a->noise >= 0.0;
        else if (k == "--noise-model") {
            const char *m = val();
            ok = m != nullptr && (std::strcmp(m, "map") == 0 || std::strcmp(m, "fused") == 0 ||
                                  std::strcmp(m, "undeclared") == 0);
            a->noise_model = !ok ? 0 : std::strcmp(m, "fused") == 0 ? 1 : std::strcmp(m, "undeclared") == 0 ? 2 : 0;
        }
        else if (k == "--drop") ok = num(&a->drop) && a->drop >= 0.0 && a->drop <= 1.0;
        else if (k == "--timeout-ms") ok = num(&a->timeout_ms) && a->timeout_ms > 0.0;
        else if (k == "--dt") ok = num(&a->dt) && a->dt > 0.0 && a->dt <= 1e-3;
        else if (k == "--tol-sdd") ok = num(&a->tol_u) && a->tol_u >= 0.0;
        else if (k == "--tol-x") ok = num(&a->tol_x) && a->tol_x >= 0.0 && a->tol_x < 1.0;
        else if (k == "--t-max") ok = num(&a->t_max) && a->t_max > 0.0;
        else if (k == "--cfm") ok = num(&a->cfm) && a->cfm > 0.0;
        else if (k == "--tau") ok = num(&a->tau) && a->tau >= kTick;
        else if (k == "--slip-tol") ok = num(&a->slip_tol) && a->slip_tol > 0.0;
        else if (k == "--cell") ok = num(&a->cell) && a->cell >= 0.01;
        else if (k == "--horizon") ok = num(&a->horizon) && a->horizon > 1.0;
        else if (k == "--tile-piece") ok = num(&a->tile_piece) && a->tile_piece >= 0.0 && a->tile_piece <= 4096.0;
        else if (k == "--dob-hz") ok = num(&a->dob_hz) && a->dob_hz >= 0.0 && a->dob_hz <= 10.0;
        else if (k == "--resist-n") ok = num(&a->resist_n) && a->resist_n >= 0.0;
        else if (k == "--tracker") {
            const char *m = val();
            ok = false;
            for (int t = TRACK_PURSUIT; m != nullptr && t <= TRACK_COURSE; ++t) {
                if (std::strcmp(m, kTrackerName[t]) == 0) {
                    a->tracker = t;
                    ok = true;
                }
            }
        }
        else if (k == "--track-w") ok = num(&a->track_w) && a->track_w > 0.0 && a->track_w <= 10.0;
        else if (k == "--track-band") ok = num(&a->track_band) && a->track_band >= 0.0 && a->track_band <= 1.0;
        else if (k == "--track-dob") ok = num(&a->track_dob) && a->track_dob >= 0.0 && a->track_dob <= 1.0;
        else if (k == "--actuator-ms") ok = num(&a->actuator_ms) && a->actuator_ms >= 0.0;
        else if (k == "--seed") ok = num(&d) && d >= 0.0, a->seed = (uint64_t)d;
        else if (k == "--gov-model") {
            const char *m = val();
            ok = m != nullptr && (std::strcmp(m, "exact3d") == 0 || std::strcmp(m, "quasi3d") == 0);
            a->gov_quasi3d = ok && std::strcmp(m, "quasi3d") == 0;
        }
        else if (k == "--load-reserve") ok = num(&a->load_reserve) && a->load_reserve >= 0.0 && a->load_reserve <= FSA_LOAD_RESERVE_MAX;
        else if (k == "--hold-ms") ok = num(&a->hold_ms) && a->hold_ms >= 0.0 && a->hold_ms <= FSA_GOV_MAX_HOLD_US / 1000.0;
        else if (k == "--path-kappa-tol") ok = num(&a->path_kappa_tol) && a->path_kappa_tol >= 0.0 && a->path_kappa_tol <= FSA_GOV_MAX_PATH_KAPPA_TOL;
        else if (k == "--margin") ok = num(&a->margin) && a->margin >= 0.0 && a->margin < 0.5;
        else if (k == "--daemon") ok = (a->link.exe = val()) != nullptr;
        else if (k == "--lcm-url") ok = (a->link.lcm_url = val()) != nullptr;
        else if (k == "--can-if") ok = (a->link.can_if = val()) != nullptr;
        else if (k == "--daemon-log") ok = (a->link.log = val()) != nullptr;
        else if (k == "--wait-s") ok = num(&a->link.wait_s) && a->link.wait_s >= 1.0;
        else if (k == "--no-plan") a->plan = false;
        else if (k == "--no-lead") a->lead = false;
        else if (k == "--steer-hold") a->steer_hold = true;
        else if (k == "--place-normal") a->place_normal = true;
        else if (k == "--heading-state") a->heading_state = true;
        else if (k == "--crab-const") a->crab_const = true;
        else if (k == "--check-ds") ok = num(&a->check_ds) && a->check_ds >= 0.001 && a->check_ds <= 1.0;
        else if (k == "--check-central") a->check_central = 1;
        else if (k == "--ignore-cap") a->ignore_cap = true;
        else if (k == "--help") { usage(stdout); std::exit(0); }
        else ok = false;
        if (!ok) {
            std::fprintf(stderr, "fsa-drive: bad or missing value for %s\n", k.c_str());
            return false;
        }
    }
    if (a->asc == nullptr || a->path == nullptr) {
        std::fprintf(stderr, "fsa-drive: --asc and --path are required\n");
        return false;
    }
    if ((a->link.exe != nullptr) != (a->link.lcm_url != nullptr) ||
        (a->link.exe == nullptr && (a->link.can_if != nullptr || a->link.log != nullptr))) {
        std::fprintf(stderr, "fsa-drive: --daemon and --lcm-url go together (--can-if, --daemon-log need them)\n");
        return false;
    }
    if (a->noise > 0.0 && !FSA_DRIVE_HAVE_NOISE) {
        // Seam: tools/noise.h (the noise branch) brings the shared sensor noise.
        std::fprintf(stderr, "fsa-drive: --noise needs tools/noise.h (not in this build)\n");
        return false;
    }
    return true;
}

// splitmix64: the frame-loss draws (deterministic from the seed).
struct Rng {
    uint64_t s;
    double uniform()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        z ^= z >> 31;
        return (double)(z >> 11) * (1.0 / 9007199254740992.0);
    }
};

// The plant's ground: the terrain file through the core's height query
// (the same surface the governor's exact oracle sees).
struct TerrainGround : bumpsim::Ground {
    const fsa_terrain *t;
    explicit TerrainGround(const fsa_terrain *terrain) : t(terrain) {}
    double z(double x, double y) const override
    {
        double h = 0.0;
        fsa_vec3 n;
        return fsa_terrain_height_normal(t, x, y, &h, &n) == FSA_OK ? h : 0.0;
    }
    bumpsim::Vec3 normal(double x, double y) const override
    {
        double h;
        fsa_vec3 n;
        if (fsa_terrain_height_normal(t, x, y, &h, &n) != FSA_OK) {
            return {0.0, 0.0, 1.0};
        }
        return {n.x, n.y, n.z};
    }
};

bumpsim::Vehicle plant_vehicle(const fsa_vehicle &v)
{
    bumpsim::Vehicle p;
    p.mass = v.mass_kg;
    p.wheelbase = v.wheelbase_m;
    p.track = v.track_m;
    p.cg_behind_front = v.cg_behind_front_m;
    p.cg_height = v.cg_height_m;
    p.ixx = v.ixx_kgm2;
    p.iyy = v.iyy_kgm2;
    p.izz = v.izz_kgm2;
    p.mu_x = v.mu_x;
    p.mu_y = v.mu_y;
    p.v_max = v.v_max_mps;
    return p;
}

// ---- The offline optimum over the whole path -------------------------

struct Offline {
    std::vector<fsa_polygon> poly;
    std::vector<double> s, s_h, x;  // 3-D and horizontal arc length, sd^2
    std::vector<fsa_interval> K;
    int n_done = 0;
};

void off_polygon(const void *ctx, int k, fsa_polygon *out)
{
    *out = static_cast<const Offline *>(ctx)->poly[(size_t)k];
}
double off_s(const void *ctx, int k) { return static_cast<const Offline *>(ctx)->s[(size_t)k]; }

// FSAs along the whole path (the spline the governor's plan uses, poses
// on the true terrain), then the backward and forward passes.
bool offline_optimum(const fsa_spline &sp, const fsa_terrain &t, const fsa_vehicle &veh,
                     double step, Offline *o)
{
    const int cap = (int)(sp.length_m / step) + 3;
    std::vector<fsa_path_point> pts((size_t)cap);
    int n = 0;
    if (fsa_path_sample(&sp, step, pts.data(), cap, &n) != FSA_OK || n < 3) {
        return false;
    }
    (void)fsa_path_solve_poses(&t, &veh, pts.data(), n, nullptr);
    (void)fsa_path_differentiate(pts.data(), n);
    const fsa_options opt = fsa_options_default();
    std::unique_ptr<fsa_x3_work> work(new fsa_x3_work);
    int m = 0;
    for (int k = 0; k < n && pts[(size_t)k].status == FSA_OK; ++k, ++m) {
        fsa_polygon p;
        if (fsa_model_eval_total(&veh, &pts[(size_t)k], &t, &opt, work.get(), &p, nullptr,
                                 nullptr) != FSA_OK || p.n == 0) {
            break;
        }
        o->poly.push_back(p);
        o->s.push_back(pts[(size_t)k].s_m);
        o->s_h.push_back(k * step);
    }
    if (m < 2) {
        return false;
    }
    m = (int)o->poly.size();
    o->K.resize((size_t)m);
    o->x.resize((size_t)m);
    fsa_reach_input in;
    in.ctx = o;
    in.polygon = off_polygon;
    in.s = off_s;
    int kept = 0;
    double t_s = 0.0;
    if (fsa_reach_profile(&in, m, 0.0, o->K.data(), &kept) != FSA_OK ||
        fsa_reach_forward(&in, kept, 0.0, o->K.data(), o->x.data(), &o->n_done, &t_s) != FSA_OK) {
        return false;
    }
    return true;
}

// Time of the optimum from its start to horizontal arc length s_h.
double offline_time_to(const Offline &o, double s_h)
{
    double t = 0.0;
    for (int k = 0; k + 1 < o.n_done && o.s_h[(size_t)k + 1] <= s_h + 1e-9; ++k) {
        const double v0 = std::sqrt(o.x[(size_t)k]), v1 = std::sqrt(o.x[(size_t)k + 1]);
        t += v0 + v1 > 0.0 ? 2.0 * (o.s[(size_t)k + 1] - o.s[(size_t)k]) / (v0 + v1) : INFINITY;
    }
    return t;
}

double offline_speed_at(const Offline &o, double s_h)
{
    if (o.n_done < 1) return 0.0;
    int k = (int)std::floor(s_h / (o.s_h.size() > 1 ? o.s_h[1] : 1.0));
    k = k < 0 ? 0 : (k >= o.n_done ? o.n_done - 1 : k);
    return std::sqrt(o.x[(size_t)k]);
}

// ---- The simulated sensor --------------------------------------------

// How the sensor's error behaves from scan to scan (--noise-model).
//  MAP: each world cell carries one deviate, the same in every scan (the
//   error of a map that has already fused its measurements: tools/noise.h,
//   as fsa-scene-log writes), declared as sigma^2.
//  FUSED: each scan measures every cell in range afresh (an independent
//   deviate per scan and cell), and the sensor's own map keeps the mean of
//   the n scans that saw the cell and declares sigma^2 / n. Assumed: the
//   terrain is static, the scans are independent (no error shared between
//   them: no pose or registration error, no bias), every scan samples the
//   governor's lattice nodes themselves (no interpolation between scans),
//   and sigma is the same at every range. Under those assumptions the mean
//   is the least-variance unbiased estimate and sigma^2 / n its variance.
//  UNDECLARED: as MAP, but the tiles declare no variance (NaN): the
//   governor reads the heights raw (the old loop; an ablation).
enum SensorNoise { NOISE_MAP = 0, NOISE_FUSED = 1, NOISE_UNDECLARED = 2 };

// The sensor: its scans so far (FUSED: the running sum and count per world
// lattice cell) and how many scans it has made.
struct Sensor {
    int model = NOISE_MAP;
    uint64_t scans = 0;
    struct Cell {
        double sum = 0.0;
        uint32_t n = 0;
    };
    std::unordered_map<uint64_t, Cell> fused;
    static uint64_t key(int64_t i, int64_t j) { return ((uint64_t)(uint32_t)i << 32) | (uint32_t)j; }

    // A tile of the true terrain within range of (x, y) on the governor's
    // (world) lattice of cell c, stamped now, with per-cell noise when
    // asked, and its variance (NaN where not measured, or not declared).
    void sense(const fsa_terrain &truth, double c, double x, double y, double range, double sigma,
               uint64_t seed, int64_t now, drive::Tile *tile)
    {
        const int32_t i0 = (int32_t)std::floor((x - range) / c);
        const int32_t j0 = (int32_t)std::floor((y - range) / c);
        const int32_t nx = (int32_t)std::ceil(2.0 * range / c) + 1, ny = nx;
        tile->h.assign((size_t)nx * (size_t)ny, NAN);
        tile->var.assign((size_t)nx * (size_t)ny, NAN);
        tile->nx = nx;
        tile->ny = ny;
        tile->cell_m = c;
        tile->x0_m = i0 * c;
        tile->y0_m = j0 * c;
        tile->cx = x;
        tile->cy = y;
        tile->stamp_us = now;
        // FUSED: this scan's deviates, independent of every other scan's
        // (the scan number mixed into the seed).
        const uint64_t scan_seed = model == NOISE_FUSED ? seed ^ (0xD1B54A32D192ED03ULL * (scans + 1)) : seed;
        ++scans;
        for (int32_t j = 0; j < ny; ++j) {
            for (int32_t i = 0; i < nx; ++i) {
                const double px = tile->x0_m + i * c, py = tile->y0_m + j * c;
                double z;
                fsa_vec3 n;
                if ((px - x) * (px - x) + (py - y) * (py - y) > range * range ||
                    fsa_terrain_height_normal(&truth, px, py, &z, &n) != FSA_OK) {
                    continue;
                }
                double var = sigma * sigma;
#if FSA_DRIVE_HAVE_NOISE
                if (sigma > 0.0) {
                    const int64_t gi = fsa_noise_index(px, c), gj = fsa_noise_index(py, c);
                    z += sigma * fsa_noise_gauss(scan_seed, gi, gj);
                    if (model == NOISE_FUSED) {
                        Cell &f = fused[key(gi, gj)];
                        f.sum += z;
                        ++f.n;
                        z = f.sum / f.n;
                        var /= f.n;
                    }
                }
#else
                (void)seed;
                (void)scan_seed;
#endif
                tile->h[(size_t)i + (size_t)nx * (size_t)j] = (float)z;
                tile->var[(size_t)i + (size_t)nx * (size_t)j] =
                    model == NOISE_UNDECLARED ? NAN : (float)var;
            }
        }
    }
};

// ---- The receiver (the controller's side of the bus) -----------------

// The library's receiver (fsa_capframe_rx_*: AUTOSAR E2E P01's check and
// the gap timeout), as a controller runs it: a frame is taken when the
// receiver calls it usable (decoded, in sequence, no timeout), and so is
// the very first one (P01 INITIAL: decoded, CRC and data ID right, only its
// sequence unknown, as fsa-drive's own check took it): a strict P01
// controller starts one frame (20 ms) later, and the loop's figures move
// with that (flat-straight's lap 3.56 -> 3.96 s: docs/results.md 9.1). The
// last frame taken is held until the controller's own timeout.
struct Receiver {
    fsa_capframe_rx rx{};
    bool have = false;
    int64_t last_good_us = 0;
    fsa_cap_msg msg{};
    long bad = 0, repeats = 0, unusable = 0, rx_timeouts = 0;
    explicit Receiver(int64_t timeout_us)
    {
        (void)fsa_capframe_rx_init(&rx, FSA_CAPFRAME_DEFAULT_DATA_ID, timeout_us);
    }
    void take(const fsa_capframe_rx_result &r, int64_t t_us)
    {
        rx_timeouts += r.timeout;
        const bool first = !have && r.e2e == FSA_E2E_P01_INITIAL && r.decode == FSA_OK && !r.timeout;
        if (fsa_capframe_rx_usable(&r) || first) {
            have = true;
            last_good_us = t_us;
            msg = r.msg;
            return;
        }
        bad += r.decode != FSA_OK && r.decode != FSA_E_ARG;
        repeats += r.e2e == FSA_E2E_P01_REPEATED;
        ++unusable;
    }
    // A frame on the bus at t_us.
    void frame(const uint8_t data[8], int64_t t_us)
    {
        fsa_capframe_rx_result r;
        if (fsa_capframe_rx_frame(&rx, t_us, data, FSA_CAPFRAME_DLC, &r) == FSA_OK) take(r, t_us);
    }
    // A receive cycle at t_us without a frame (the receiver's timeout).
    void none(int64_t t_us)
    {
        fsa_capframe_rx_result r;
        if (fsa_capframe_rx_none(&rx, t_us, &r) == FSA_OK) rx_timeouts += r.timeout;
    }
    bool fresh(int64_t now_us, int64_t timeout_us) const
    {
        return have && now_us - last_good_us <= timeout_us;
    }
};

struct InFlight {
    int64_t due_us;
    uint8_t data[8];
};

// ---- The vehicle's own point's FSA (the check) -----------------------

// The FSA at the vehicle's own state on the TRUE terrain (the terrain
// file itself, not the governor's map): three points 0.1 m apart along the
// arc of its yaw rate from where it is, posed on the truth, point 0
// differentiated one-sided (fsa_path_differentiate_at; --check-ds,
// --check-central: other spacings, or the points centred on the vehicle),
// its total FSA under the model of v. A violation is (sdd, sd^2) outside it by more
// than tol_u at sd^2 (1 - tol_x).
struct Oracle {
    fsa_vehicle v;
    // The stencil (Args::check_ds, check_central): ds apart, point 0 the
    // vehicle's (one-sided) or the middle one (centred).
    double check_ds = 0.1;
    int check_central = 0;
    std::unique_ptr<fsa_x3_work> work{new fsa_x3_work};
    // The last check's slice at sd^2 (1 - tol_x), m/s^2 (NaN: empty), and
    // the FSA's top speed sqrt(max sd^2), m/s (0: empty): the CSV's view of
    // what a violation was against.
    double lo = NAN, hi = NAN, v_top = 0.0;
    // The last check's point: its pose and path derivatives (--step-csv's
    // loads of the model at the plant's state, LoadProbe).
    fsa_path_point pt{};
    // 1: checked, *viol set; 0: the pose or derivatives failed (unchecked).
    // course: the direction (rad) of the CG's horizontal velocity, along
    // which the three points go; each is posed with the body's heading
    // (st.psi_rad, turning with k): the state's path tangent is the CG's
    // velocity, its orientation the body's. A tricycle with fixed rear
    // wheels crabs, its CG velocity asin(b k) left of its heading in a
    // left turn (docs/results.md section 7), so its centripetal
    // acceleration has a rearward component v^2 b k^2 in the body (0.45
    // m/s^2 at 6 m/s on rho = 8 m) that the FSA at heading = tangent does
    // not have: there braking at -1.02 m/s^2 is inside, where the plant
    // tips at -0.86 (closed form, section 9.7). course = st.psi_rad: the
    // heading-is-tangent check of before (--heading-state).
    // k_course: the curvature of the CG's horizontal course, 1/m (NaN: the
    // heading's, yaw rate / speed: a constant crab).
    int check(const fsa_terrain &truth, const fsa_vehicle_state &st, double course, double u,
              double x, double tol_u, double tol_x, int *viol, double k_course = NAN)
    {
        lo = hi = NAN;
        v_top = 0.0;
        fsa_path_point p[3];
        const double ds = check_ds;
        double k = st.speed_mps > 0.5 ? st.yaw_rate_rps / st.speed_mps : 0.0;
        k = std::fmax(-1.0, std::fmin(1.0, k));
        const double kc = std::isnan(k_course) ? k : std::fmax(-1.0, std::fmin(1.0, k_course));
        double px = st.x_m, py = st.y_m, psi = st.psi_rad, chi = course;
        if (check_central) { /* start one step behind: the stencil centred on the vehicle */
            chi -= kc * ds;
            psi -= k * ds;
            px -= ds * std::cos(chi + 0.5 * kc * ds);
            py -= ds * std::sin(chi + 0.5 * kc * ds);
        }
        for (int i = 0; i < 3; ++i) {
            std::memset(&p[i], 0, sizeof p[i]);
            p[i].x_m = px;
            p[i].y_m = py;
            p[i].psi_rad = psi;
            if (fsa_pose_solve_from(&truth, &v, px, py, psi, 1e-10, i > 0 ? &p[i - 1].pose : nullptr,
                                    &p[i].pose) != FSA_OK) {
                return 0;
            }
            p[i].s_m = i == 0 ? 0.0 : p[i - 1].s_m + fsa_v3_norm(fsa_v3_sub(p[i].pose.c, p[i - 1].pose.c));
            p[i].status = FSA_OK;
            px += ds * std::cos(chi + 0.5 * kc * ds);
            py += ds * std::sin(chi + 0.5 * kc * ds);
            chi += kc * ds;
            psi += k * ds;
        }
        const int c = check_central ? 1 : 0;
        if (fsa_path_differentiate_at(&p[0], &p[1], &p[2], &p[c]) != FSA_OK) {
            return 0;
        }
        p[c].status = FSA_OK;
        pt = p[c];
        fsa_polygon poly;
        const fsa_options opt = fsa_options_default();
        if (fsa_model_eval_total(&v, &p[c], &truth, &opt, work.get(), &poly, nullptr, nullptr) !=
            FSA_OK) {
            return 0;
        }
        for (int i = 0; i < poly.n; ++i) v_top = std::fmax(v_top, std::sqrt(std::fmax(0.0, poly.x[i])));
        const double xs = x * (1.0 - tol_x);
        if (poly.n == 0 || !fsa_polygon_u_range_at(&poly, xs, 1e-9 * (1.0 + xs), &lo, &hi)) {
            lo = hi = NAN;
            *viol = 1;
            return 1;
        }
        *viol = u < lo - tol_u || u > hi + tol_u;
        return 1;
    }
};


// ---- --step-csv: the loads the rigid body needs (docs/results.md 9.9) --

// The normal forces N_i of the three contacts from the six Newton-Euler
// equations of the rigid body (world frame, about the CG):
//   sum_i f_i + m g = m a,   sum_i r_i x f_i = I_w alpha + omega x I_w omega,
// f_i = N_i n_i + W_i (n_i x l_i) + P_i: a lateral row W_i and the applied
// force P_i (the plant's: the traction or braking force shared by the
// loads of the step before, along the rolling direction l_i), so that with the plant's own
// contacts and accelerations it gives the plant's loads back, and with the
// model's (pose, W_s, W_ss) the loads the model's motion needs. 6 x 6,
// Gaussian elimination with partial pivoting; false if singular.
struct LoadGeom {
    fsa_vec3 r[3], n[3], l[3];  // contact - CG, normal, rolling direction, world
};
bool solve_loads(const fsa_vehicle &veh, const fsa_mat3 &R, const LoadGeom &g, const fsa_vec3 P[3],
                 const fsa_vec3 &a, const fsa_vec3 &alpha, const fsa_vec3 &w, double N[3],
                 double W[3] = nullptr)
{
    double M[6][7];
    const double I[3] = {veh.ixx_kgm2, veh.iyy_kgm2, veh.izz_kgm2};
    // I_w = R diag(I) R^T
    double Iw[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            Iw[i][j] = 0.0;
            for (int k = 0; k < 3; ++k) Iw[i][j] += R.m[i][k] * I[k] * R.m[j][k];
        }
    const double wv[3] = {w.x, w.y, w.z}, av[3] = {alpha.x, alpha.y, alpha.z};
    double Iw_w[3], Iw_a[3];
    for (int i = 0; i < 3; ++i) {
        Iw_w[i] = Iw_a[i] = 0.0;
        for (int j = 0; j < 3; ++j) {
            Iw_w[i] += Iw[i][j] * wv[j];
            Iw_a[i] += Iw[i][j] * av[j];
        }
    }
    const fsa_vec3 gyr = fsa_v3_cross(w, fsa_vec3{Iw_w[0], Iw_w[1], Iw_w[2]});
    const double m = veh.mass_kg;
    double rhs[6] = {m * a.x, m * a.y, m * (a.z + kG0), Iw_a[0] + gyr.x, Iw_a[1] + gyr.y,
                     Iw_a[2] + gyr.z};
    for (int i = 0; i < 3; ++i) {  // the applied forces are known
        const fsa_vec3 mp = fsa_v3_cross(g.r[i], P[i]);
        rhs[0] -= P[i].x;
        rhs[1] -= P[i].y;
        rhs[2] -= P[i].z;
        rhs[3] -= mp.x;
        rhs[4] -= mp.y;
        rhs[5] -= mp.z;
    }
    for (int i = 0; i < 3; ++i) {
        const fsa_vec3 fn = g.n[i], fw = fsa_v3_cross(g.n[i], g.l[i]);
        const fsa_vec3 mn = fsa_v3_cross(g.r[i], fn), mw = fsa_v3_cross(g.r[i], fw);
        const double cn[6] = {fn.x, fn.y, fn.z, mn.x, mn.y, mn.z}, cw[6] = {fw.x, fw.y, fw.z, mw.x, mw.y, mw.z};
        for (int k = 0; k < 6; ++k) {
            M[k][i] = cn[k];
            M[k][3 + i] = cw[k];
        }
    }
    for (int k = 0; k < 6; ++k) M[k][6] = rhs[k];
    for (int col = 0; col < 6; ++col) {
        int piv = col;
        for (int k = col + 1; k < 6; ++k)
            if (std::fabs(M[k][col]) > std::fabs(M[piv][col])) piv = k;
        if (std::fabs(M[piv][col]) < 1e-12) return false;
        for (int j = 0; j < 7; ++j) std::swap(M[col][j], M[piv][j]);
        for (int k = 0; k < 6; ++k) {
            if (k == col) continue;
            const double f = M[k][col] / M[col][col];
            for (int j = col; j < 7; ++j) M[k][j] -= f * M[col][j];
        }
    }
    for (int i = 0; i < 3; ++i) {
        N[i] = M[i][6] / M[i][i];
        if (W != nullptr) W[i] = M[3 + i][6] / M[3 + i][3 + i];
    }
    return true;
}

fsa_vec3 v3(const bumpsim::Vec3 &v) { return {v.x, v.y, v.z}; }
fsa_vec3 mat_vec(const fsa_mat3 &R, const fsa_vec3 &v)
{
    return {R.m[0][0] * v.x + R.m[0][1] * v.y + R.m[0][2] * v.z, R.m[1][0] * v.x + R.m[1][1] * v.y + R.m[1][2] * v.z,
            R.m[2][0] * v.x + R.m[2][1] * v.y + R.m[2][2] * v.z};
}

// ---- The longitudinal controller's disturbance observer ---------------

// The resistive force along the heading that the force command does not
// model (the rigid wheels' scrub in a turn, their lateral rows' share
// along the motion, a resistance like --resist-n, a gravity error), N:
// from one tick's measured mean acceleration a (the change of the speed
// along the heading over the tick, m/s^2), the actuator's mean force over
// that tick from the controller's own model of its actuator (first order,
// --actuator-ms: here the plant's actuator itself) and gravity's share
// along the heading (g0 f_z, the mean of the tick's two ends),
//   d = F_act - m g0 f_z - m a,
// low-passed with bandwidth hz (first order, discrete at the tick), and
// bounded by 0.1 m g0 (a rolling-resistance coefficient of 0.1, soft
// ground; what exceeds it is not a resistance but an impact or a tip,
// which the force must not chase). Updated only while its inputs mean
// what they say: moving (above 0.5 m/s at both ends of the tick), tracking
// (not stopping on full brakes, whose force at rest is the brakes' hold,
// not the command), the plant settled on its wheels. The force command
// adds the estimate: m (a_cmd + g0 f_z) + d.
struct ForceObserver {
    double alpha = 0.0;  // per-tick gain 1 - exp(-2 pi hz T)
    double lim = 0.0;    // |d| bound, N
    double m = 0.0;      // kg
    double d = 0.0;      // the estimate, N
    ForceObserver(double hz, double mass)
        : alpha(1.0 - std::exp(-2.0 * kPi * hz * kTick)), lim(0.1 * mass * kG0), m(mass) {}
    void update(double a_meas, double f_act_mean, double g_along)
    {
        const double raw = f_act_mean - m * g_along - m * a_meas;
        d += alpha * (raw - d);
        d = std::fmax(-lim, std::fmin(lim, d));
    }
};

// ---- Path following ---------------------------------------------------

struct Follower {
    const fsa_spline *sp;
    double s_h = 0.0;  // progress, horizontal arc length of the nearest point
    double lat_m = 0.0;  // signed lateral error from the path at s_h (+ left of it), m
    void project(double x, double y)
    {
        double best = INFINITY, at = s_h;
        for (int k = 0; k <= 250; ++k) {  // s_h - 0.5 .. s_h + 2 every 1 cm
            const double s = s_h - 0.5 + 0.01 * k;
            double px, py, psi;
            if (fsa_spline_eval(sp, s, &px, &py, &psi) != FSA_OK) continue;
            const double d = (px - x) * (px - x) + (py - y) * (py - y);
            if (d < best) {
                best = d;
                at = s < 0.0 ? 0.0 : (s > sp->length_m ? sp->length_m : s);
            }
        }
        s_h = at;
        double px, py, ppsi;
        lat_m = fsa_spline_eval(sp, s_h, &px, &py, &ppsi) == FSA_OK
                    ? -(x - px) * std::sin(ppsi) + (y - py) * std::cos(ppsi)
                    : 0.0;
    }
    // The path's curvature at s (central difference of its heading over
    // 0.2 m), 1/m.
    double curvature() const { return curvature_at(s_h); }
    double curvature_at(double s) const
    {
        double px, py, p0, p1;
        const double s0 = std::fmax(0.0, s - 0.1), s1 = std::fmin(sp->length_m, s + 0.1);
        if (s1 <= s0 || fsa_spline_eval(sp, s0, &px, &py, &p0) != FSA_OK ||
            fsa_spline_eval(sp, s1, &px, &py, &p1) != FSA_OK) {
            return 0.0;
        }
        return std::remainder(p1 - p0, 2.0 * kPi) / (s1 - s0);
    }
    // Pure pursuit from the rear axle of the kinematic tricycle (default).
    // Its look-ahead of max(2 m, 0.6 v) cuts corners: the plant turns before
    // a turn of the path and runs inside it (0.37 m on random-3 at 7.9 m/s),
    // so its curvature is not quite the path's, for which the governor's
    // FSAs hold; the CG tracker (track) follows the curvature, but measured
    // over the sweep it did not do better (docs/results.md section 9.3).
    double pursuit(const fsa_vehicle &v, double x, double y, double psi, double speed) const
    {
        const double b = v.wheelbase_m - v.cg_behind_front_m;
        const double rx = x - b * std::cos(psi), ry = y - b * std::sin(psi);
        const double ld = std::fmax(2.0, 0.6 * speed);
        double px, py, ppsi;
        (void)fsa_spline_eval(sp, s_h + ld, &px, &py, &ppsi);
        if (s_h + ld > sp->length_m) {  // beyond the end: along the end tangent
            const double extra = s_h + ld - sp->length_m;
            px += extra * std::cos(ppsi);
            py += extra * std::sin(ppsi);
        }
        const double alpha = std::atan2(py - ry, px - rx) - psi;
        const double d = std::hypot(px - rx, py - ry);
        return std::atan2(2.0 * v.wheelbase_m * std::sin(alpha), std::fmax(d, 0.5));
    }
    // The CG path tracker (--tracker cg): the path's curvature as feed-forward,
    // converted for the tricycle's geometry, plus feedback on the CG's
    // lateral error and course error. The path is the CG's (the governor
    // poses the CG on it). Rear wheels fixed at b = L - a behind the CG: a
    // CG circle of curvature k has the rear axle on radius sqrt(1/k^2 - b^2),
    // so the steering angle is atan(L k / sqrt(1 - (b k)^2)), and the CG's
    // velocity is asin(b k) off the heading (the crab of docs/results.md
    // section 7), which the course error uses (the CG's velocity direction,
    // measured). Feedback: the course error relaxes towards the course that
    // closes the lateral error at rate kLat (e' = -kLat e), with rate
    // kCourse (kCourse > kLat: the inner loop faster, a cascade); both
    // 1/s, independent of speed above kVSoft; below it the gains fall with
    // the speed (as Stanley's softening constant: at rest a 0.2 m error
    // must not turn the wheel to its lock). Feed-forward curvature is read
    // half a tick ahead (the steering is held for the tick). The steering
    // angle is limited to kLock (the paths' tightest turn, hill-crater's
    // 8 m, needs 0.20 rad).
    static constexpr double kLat = 1.5, kCourse = 6.0, kVSoft = 2.0, kLock = 0.6;
    double track(const fsa_vehicle &v, double course, double speed) const
    {
        const double b = v.wheelbase_m - v.cg_behind_front_m;
        double px, py, ppsi;
        (void)fsa_spline_eval(sp, s_h, &px, &py, &ppsi);
        const double vs = std::fmax(speed, kVSoft);
        const double k_ff = curvature_at(s_h + 0.5 * speed * kTick);
        const double want = -std::atan(kLat * lat_m / vs);  // course error closing e
        const double err = std::remainder(course - ppsi, 2.0 * kPi);
        double k = k_ff - kCourse * (err - want) / vs;
        const double k_lim = 0.9 / std::fmax(b, 1e-3);  // keep b k < 1 (the rear axle's radius)
        k = std::fmax(-k_lim, std::fmin(k_lim, k));
        const double delta = std::atan(v.wheelbase_m * k / std::sqrt(1.0 - b * b * k * k));
        return std::fmax(-kLock, std::fmin(kLock, delta));
    }
    // The course-curvature tracker (--tracker course). What the governor's
    // FSAs assume is the CG's course curving as the path does (its
    // curvature at the CG; docs/model.md §Tracking tolerance bounds the
    // difference by path_curvature_tol), so this tracker commands that
    // curvature itself, by inverting the kinematic tricycle exactly (the
    // kinematic bicycle referred to the CG: Rajamani, Vehicle Dynamics and
    // Control, 2nd ed. 2012, section 2.2): with the CG b = L - a ahead of the fixed rear axle and the front
    // wheel at delta, the CG's velocity is beta = atan(b tan(delta) / L)
    // off the heading (the crab) and the heading turns at sin(beta) / b per
    // metre of the CG's travel (the rear axle's yaw rate v_r tan(delta) / L
    // with v_r = v cos(beta)), so the course chi = psi + beta turns by
    //   d chi = d beta + sin(beta) ds / b            (1)
    // over a distance ds. The crab is a function of the wheel's angle, so
    // a tick's steering (the wheel moves linearly from its angle delta0 to
    // the command over the tick, beta about so too) that turns the course
    // by k_d ds solves beta1 - beta0 + ds sin((beta0 + beta1) / 2) / b =
    // k_d ds for beta1 (Newton; exact for a constant k_d up to the
    // midpoint rule): the course curves at k_d from the tick's start, the
    // crab following behind (it relaxes to asin(b k_d) over ~ b). Steering
    // for the path's curvature alone (pursuit, the cg tracker's atan(L k /
    // sqrt(1 - (b k)^2))) turns the course by the crab's change on top,
    // d beta / ds = b dk / ds, where the path's curvature changes.
    // The desired course curvature is the path's (at the middle of the
    // tick's travel ahead of the projection) plus a feedback on the lateral error
    // e (m, + left) and the course error c = chi - psi_path (rad) that
    // makes the error a critically damped second-order system in distance
    // (e' = c, c' = k_d - k_path):
    //   k_d = k_path + sat_band(-w^2 e - 2 w c),
    // w (1/m, --track-w) its spatial bandwidth, the saturation band (1/m,
    // --track-band) the most the feedback adds to the path's curvature. A
    // saturated linear feedback of a double integrator stays globally
    // stable (Sussmann, Sontag & Yang 1994, IEEE TAC 39(12)), and the
    // commanded course curvature is within band of the path's at every
    // tick: with no slip the course's curvature error is that, plus what
    // the midpoint rule and the plant's speed change over the tick leave.
    // The pose is the measured one (CG position, velocity direction, the
    // wheel's angle); the plan is the path: no map, no cap.
    double k_cmd_prev = NAN;  // course_track: the course curvature its last tick's steering makes, 1/m
    double k_dist = 0.0;      // course_track: the observed course curvature the kinematics does not make, 1/m
    double course_track(const fsa_vehicle &v, double course, double speed, double accel, double delta0, double w,
                        double band, double k_meas, double dob)
    {
        const double L = v.wheelbase_m, b = std::fmax(v.wheelbase_m - v.cg_behind_front_m, 1e-3);
        double px, py, ppsi;
        (void)fsa_spline_eval(sp, s_h, &px, &py, &ppsi);
        // The tick's travel at the longitudinal controller's commanded
        // acceleration (accel, m/s^2): from rest at 7.8 m/s^2 the speed at the
        // tick's start alone is 8 % short at 1 m/s, and the heading's share
        // of (1) with it.
        const double ds = std::fmax(0.0, (speed + 0.5 * accel * kTick) * kTick);
        const double c = std::remainder(course - ppsi, 2.0 * kPi);
        const double fb = std::fmax(-band, std::fmin(band, -w * w * lat_m - 2.0 * w * c));
        const double k_want = curvature_at(s_h + 0.5 * ds) + fb;
        // The observer (--track-dob g): what the last tick's course turned by
        // beyond the kinematics (a rear wheel sliding sideways where the
        // ground twists between the rear contacts, docs/results.md 9.9),
        // low-passed with g a tick and bounded (0.2 1/m: an impact's turn is
        // not a slide the steering can answer), steered against.
        if (dob > 0.0 && std::isfinite(k_meas) && std::isfinite(k_cmd_prev)) {
            k_dist += dob * ((k_meas - k_cmd_prev) - k_dist);
            k_dist = std::fmax(-0.2, std::fmin(0.2, k_dist));
        }
        const double k_d = k_want - k_dist;
        const double beta0 = std::atan(b * std::tan(delta0) / L);
        double beta1 = beta0;
        for (int it = 0; it < 4; ++it) {  // g(beta1) = 0, g' >= 1 - ds / 2b > 0 below 40 m/s
            const double mid = 0.5 * (beta0 + beta1);
            const double g = beta1 - beta0 + ds * std::sin(mid) / b - k_d * ds;
            beta1 -= g / (1.0 + 0.5 * ds * std::cos(mid) / b);
        }
        const double beta_lim = std::atan(b * std::tan(kLock) / L);
        beta1 = std::fmax(-beta_lim, std::fmin(beta_lim, beta1));
        k_cmd_prev = ds > 1e-3 ? (beta1 - beta0 + ds * std::sin(0.5 * (beta0 + beta1)) / b) / ds : NAN;
        return std::atan(L * std::tan(beta1) / b);
    }
};

// The CG's speed in the body's ground plane: its velocity vel less the
// component along the body's z axis up (m/s).
double ground_plane_speed(const bumpsim::Vec3 &vel, const bumpsim::Vec3 &up)
{
    const double v_up = vel.x * up.x + vel.y * up.y + vel.z * up.z;
    return std::sqrt(std::fmax(0.0, vel.x * vel.x + vel.y * vel.y + vel.z * vel.z - v_up * v_up));
}

// Plan vertices ahead of the vehicle (every 1 m, the governor's bound of
// 64), as a planner would send them.
int plan_ahead(const fsa_spline &sp, double s_h, double *xy)
{
    int n = 0;
    for (int k = 0; k < FSA_GOV_PLAN_MAX_VERTICES; ++k) {
        const double s = s_h - 1.0 + k;
        if (s > sp.length_m) break;
        double psi;
        (void)fsa_spline_eval(&sp, s < 0.0 ? 0.0 : s, &xy[2 * n], &xy[2 * n + 1], &psi);
        if (n > 0 && xy[2 * n] == xy[2 * n - 2] && xy[2 * n + 1] == xy[2 * n - 1]) continue;
        ++n;
    }
    return n;
}

// Open path for writing into *f (left NULL when path is NULL); false, with
// a message, when it cannot be opened.
bool open_output(const char *path, FILE **f)
{
    *f = nullptr;
    if (path != nullptr && (*f = std::fopen(path, "w")) == nullptr) {
        std::fprintf(stderr, "fsa-drive: cannot write %s\n", path);
        return false;
    }
    return true;
}

}  // namespace

int main(int argc, char **argv)
{
    Args a;
    if (!parse(argc, argv, &a)) {
        usage(stderr);
        return 2;
    }
    fsa_file_error err;
    fsa_terrain truth;
    fsa_cell *cells = nullptr;
    double *xy = nullptr;
    int n_xy = 0;
    fsa_vehicle veh = fsa_vehicle_default();
    if (fsa_read_asc(a.asc, &truth, &cells, &err) != FSA_FILE_OK ||
        fsa_read_path_csv(a.path, &xy, &n_xy, &err) != FSA_FILE_OK ||
        (a.vehicle != nullptr && fsa_read_vehicle_ini(a.vehicle, &veh, &err) != FSA_FILE_OK)) {
        std::fprintf(stderr, "fsa-drive: %s\n", err.msg);
        return 1;
    }
    if (!a.gov_quasi3d) {  // the vehicle the plant is (Args::gov_quasi3d)
        veh.model.kind = FSA_MODEL_EXACT3D;
        veh.model.contacts = FSA_CONTACTS_TRICYCLE;
    }
    if (a.v_desired > 0.0) {
        veh.v_max_mps = a.v_desired;  // the vehicle's set speed is its top speed here
    }
    const double v_des = veh.v_max_mps;
    std::vector<fsa_spline_knot> knots((size_t)n_xy);
    fsa_spline sp;
    if (fsa_spline_fit(&sp, knots.data(), n_xy, xy, n_xy) != FSA_OK) {
        std::fprintf(stderr, "fsa-drive: cannot fit the path\n");
        return 1;
    }

    // The offline optimum: same vehicle, same FSAs, the whole path, at the
    // terrain file's own resolution (0.02 .. 0.25 m): at a fixed 0.25 m the
    // road bump's 0.5 m cosine fell between the points and the "optimum"
    // crossed it at 4.5 m/s where the FSA allows 1.35 (laps below 1.0).
    Offline off;
    const double off_step = std::fmin(0.25, std::fmax(0.02, truth.cell_m));
    if (!offline_optimum(sp, truth, veh, off_step, &off)) {
        std::fprintf(stderr, "fsa-drive: no FSA at the path's start (offline pass)\n");
        return 1;
    }
    const double s_lap = sp.length_m - 1.0;  // the lap ends 1 m before the path's end
    const double t_opt = offline_time_to(off, s_lap);
    const double t_max = a.t_max > 0.0 ? a.t_max : (std::isfinite(t_opt) ? 3.0 * t_opt : 60.0) + 10.0;

    // The governor in the loop.
    fsa_governor_config gc = fsa_governor_config_default();
    gc.vehicle = veh;
    if (a.load_reserve >= 0.0) {
        gc.vehicle.load_reserve = a.load_reserve;  // the governor's only (Args::load_reserve)
    }
    gc.path_curvature_tol_m1 = a.path_kappa_tol;  // the governor's only (Args::path_kappa_tol)
    gc.hold_us = (int64_t)std::llround(a.hold_ms * 1000.0);  // hold-robust FSAs (0: none)
    gc.cell_m = a.cell;
    gc.step_m = a.cell;
    gc.horizon_m = a.horizon;
    if (gc.horizon_m > 0.45 * gc.map_nx * gc.cell_m) {  // inside the map around the vehicle
        gc.horizon_m = 0.45 * gc.map_nx * gc.cell_m;
    }
    if (gc.horizon_m / gc.step_m + 1 > gc.max_points) {
        gc.step_m = gc.horizon_m / (gc.max_points - 1);
    }
    // The governor's latency: the frame's delay, the period it is held, the
    // actuator's lag.
    const double gov_lat_ms =
        a.gov_latency_ms >= 0.0 ? a.gov_latency_ms : a.latency_ms + kTick * 1e3 + a.actuator_ms;
    gc.actuation_latency_us = (int64_t)std::llround(gov_lat_ms * 1000.0);
    double x0, y0, psi0;
    (void)fsa_spline_eval(&sp, 0.0, &x0, &y0, &psi0);
    std::string link_err;
    std::unique_ptr<drive::CapSource> link =
        a.link.exe != nullptr ? drive::daemon(gc, a.link, &link_err) : drive::in_process(gc, x0, y0, &link_err, (int32_t)a.tile_piece);
    if (link == nullptr) {
        std::fprintf(stderr, "fsa-drive: %s\n", link_err.c_str());
        return 1;
    }
    Oracle ora_model, ora_exact;
    ora_model.v = veh;
    ora_model.v.v_max_mps = 100.0;  // the check is the FSA's, not the set speed
    ora_exact.v = ora_model.v;
    ora_exact.v.model.kind = FSA_MODEL_EXACT3D;
    ora_exact.v.model.contacts = FSA_CONTACTS_TRICYCLE;
    ora_model.check_ds = ora_exact.check_ds = a.check_ds;
    ora_model.check_central = ora_exact.check_central = a.check_central;

    // The plant.
    TerrainGround ground(&truth);
    bumpsim::Options po;
    po.dt = a.dt;
    po.cfm = a.cfm;
    // A slide is a contact moving sideways faster than 2 cm/s: the scenes'
    // 1 mm/s is for steady runs, a path follower's steering transients
    // creep a few mm/s without sliding.
    po.slip_tol = a.slip_tol;
    const bumpsim::Vehicle pv = plant_vehicle(veh);
    bumpsim::Plant plant(pv, ground, po);
    // The core poses the CG straight above the path's point (docs/model.md §Pose);
    // bumpsim places it h along the ground's normal from the
    // point it is given: place it from the point h n below the path's start
    // (the horizontal part), so that its CG starts on the path (the 20 deg
    // side slope put it 0.205 m downhill, which the path tracker then had to
    // close at the start).
    // It starts in the core's three-contact pose at that point (every wheel
    // on the ground at once): placed by the normal under the CG and raised
    // until no wheel was below the ground, on hill-crater's slope it hung a
    // rear wheel for 0.1 s, which then dropped, and the rear wheels bounced
    // (0 to 10 x static) after the observer had started: a lift-off at
    // 0.16 s before anything was driven (--place-normal keeps that).
    {
        fsa_pose p0;
        if (!a.place_normal && fsa_pose_solve_from(&truth, &veh, x0, y0, psi0, 1e-10, nullptr, &p0) == FSA_OK) {
            plant.place_pose(p0.R.m, {p0.c.x, p0.c.y, p0.c.z});
        } else {
            const bumpsim::Vec3 n0 = ground.normal(x0, y0);
            plant.place(x0 - pv.cg_height * n0.x, y0 - pv.cg_height * n0.y, psi0, 0.0);
        }
    }
    bumpsim::Outcome outcome = bumpsim::fresh_outcome();

    FILE *csv = nullptr;
    if (!open_output(a.csv, &csv)) {
        return 1;
    }
    if (csv != nullptr) {
        std::fprintf(csv, "t_s,s_h_m,x_m,y_m,speed_mps,sdd_mps2,cap_mps,frame_cap_mps,sdd_min_mps2,"
                          "sdd_max_mps2,flags,reason,v_opt_mps,viol_model,viol_exact,n_min,mode,"
                          "exact_lo_mps2,exact_hi_mps2,exact_vtop_mps,a_cmd_mps2,lat_err_m,kappa_path_1pm,"
                          "kappa_plant_1pm,dob_n\n");
    }

    FILE *step_csv = nullptr;
    constexpr long kHist = 51;  // --step-course: 10 ms of velocities at dt 0.2 ms
    std::vector<bumpsim::Vec3> vel_hist((size_t)kHist, bumpsim::Vec3{0.0, 0.0, 0.0});
    long step_no = 0;
    if (!open_output(a.step_csv, &step_csv)) {
        return 1;
    }
    if (step_csv != nullptr) {
        std::fprintf(step_csv, "t_s,force_cmd_n,force_n,steer_rad,v_fwd_mps,n_front,n_rl,n_rr,lifted,"
                               "exact_lo_mps2,exact_hi_mps2,"
                               "roll_p,pitch_p,roll_m,pitch_m,wx_p,wy_p,wz_p,wx_m,wy_m,wz_m,ax_p,ay_p,az_p,ax_m,ay_m,az_m,dz_cg,"
                               "nA_f,nB_f,nC_f,nD_f,gap_f,dq_f,nA_rl,nB_rl,nC_rl,nD_rl,gap_rl,dq_rl,nA_rr,nB_rr,nC_rr,nD_rr,gap_rr,dq_rr,u_mps2,sd_mps,"
                               "nE_f,nE_rl,nE_rr,nF_f,nF_rl,nF_rr,lx_p,ly_p,lz_p,lx_m,ly_m,lz_m,k_chk,lat_m,k_path,crab_rad,"
                               "wuse_f,wuse_rl,wuse_rr,slip_f_mps,slip_rl_mps,slip_rr_mps,rear_rows_rad\n");
    }
    // The first step at which the observer saw a wheel lift: when, which.
    double first_lift_s = NAN;
    int first_lift_wheel = -1;
    // ... and a slide: when, which (0 lateral, 1 longitudinal).
    double first_slide_s = NAN;
    int first_slide = -1;

    Follower fol{&sp};
    Rng rng{a.seed};
    std::vector<InFlight> bus;
    drive::Tile tile;
    Sensor sensor;
    sensor.model = a.noise_model;
    drive::Tick tk;
    std::vector<double> plan_xy(2 * FSA_GOV_PLAN_MAX_VERTICES);
    const int64_t lat_us = (int64_t)std::llround(a.latency_ms * 1000.0);
    const int64_t timeout_us = (int64_t)std::llround(a.timeout_ms * 1000.0);
    Receiver rx(timeout_us);
    const int64_t sensor_us = (int64_t)std::llround(a.sensor_period_ms * 1000.0);
    const long steps_per_tick = std::lround(kTick / a.dt);
    long viol_pre_lift = 0;  // exact-model violations before the first lift-off
    long viol_model = 0, viol_exact = 0, unchecked = 0, ticks = 0, stop_ticks = 0, stops = 0;
    long timeouts = 0, lost = 0, reasons[FSA_REASON_LAST + 2] = {0};
    double lap = INFINITY, v_prev = 0.0, a_cmd = 0.0, force = 0.0, steer = 0.0, worst_x = 0.0;
    double steer_wheel = 0.0;  // the front wheel's angle at the end of the last step, rad
    bool was_stop = false, in_timeout = false, settled = false;
    // The plant rolled over (its body's up axis more than 60 deg from the
    // ground's normal under the CG): the run ends there (kRollCos).
    bool rolled = false;
    double rolled_t = NAN, rolled_s = NAN;
    ForceObserver dob(a.dob_hz, pv.mass);
    // The last tick's inputs to the observer: its mean actuator force, its
    // start's speed along the heading and gravity share, whether it was
    // observable (see ForceObserver).
    double f_mean_prev = 0.0, vf_prev = 0.0, gz_prev = 0.0;
    bool obs_prev = false;
    // The controller's realisation of the frames (acc_out): ticks, with
    // the frame's interval unchanged for kSettleTicks (100 ms, over 3 x the
    // 30 ms actuator lag), at which the plant's mean acceleration left it
    // by more than --tol-sdd.
    constexpr int kSettleTicks = 5;
    double fr_lo = NAN, fr_hi = NAN, iv_lo = NAN, iv_hi = NAN;
    int iv_age = 0;
    long acc_out = 0, acc_ticks = 0;
    int64_t now = 0;
    const double a_lim = 0.5 * veh.mu_x * kG0;  // the cap-ignoring driver's limit
    // A STOP frame (or none, or a stale one) promises nothing: full brakes.
    const double a_stop = -veh.mu_x * kG0;

    bumpsim::Vec3 vel_tick_prev{0.0, 0.0, 0.0};  // the CG's velocity at the tick before (k_course)
    // The tracking's curvature error |k_course - k_path| per tick (1/m;
    // k_path at the tick's mid-progress) while settled, moving and before
    // the first lift-off (after it the plant is on two wheels: no tracker's
    // doing); and its largest over every tick.
    // aerr: the same error as a lateral acceleration, v^2 |k_course - k_path|
    // (m/s^2; v the tick's mean horizontal speed): what the FSA leaves out.
    // kexc: the course's excess curvature in the path's turning direction,
    // max(0, sgn(k_path) (k_course - k_path)) (|k_path| >= 1e-3 1/m, else
    // the whole |k_course - k_path|): the side that adds lateral load; a
    // tracker that turns less than the path keeps the rest as a margin.
    std::vector<double> kerr, aerr, kexc;
    double kerr_all_max = 0.0, s_tick_prev = 0.0;
    for (; now * 1e-6 <= t_max; now += kTickUs) {
        const bumpsim::Vec3 c = plant.cg(), f = plant.forward();
        // Signed speed along the heading for the controller (a braking
        // force must never push a vehicle at rest backwards), >= 0 for the
        // governor.
        const bumpsim::Vec3 vel = plant.velocity();
        const double v_fwd = vel.x * f.x + vel.y * f.y + vel.z * f.z;
        // The speed the governor, the controller and the check take: the
        // CG's speed in the body's ground plane (its velocity less the
        // component along the body's z axis: the FSA's sd where the CG
        // follows the ground, without the bounce of an impact), while it
        // moves forward. Not the speed along the heading: a tricycle with
        // fixed rear wheels crabs in a turn, its CG velocity asin(b k) off
        // the heading, and v_fwd = cos(crab) sd (0.5 % low on rho = 8 m:
        // 1 % in sd^2, which the cap then let the plant exceed).
        // --heading-state: v_fwd.
        const double v_cg = ground_plane_speed(vel, plant.up());
        const double psi = std::atan2(f.y, f.x),
                     v = v_fwd <= 0.0 ? 0.0 : a.heading_state ? v_fwd : v_cg;
        fol.project(c.x, c.y);
        // A rolled plant is not a vehicle any more: bumpsim's body has no
        // collision shape, only its wheels touch the ground, so a tricycle
        // that tips over (its static tip angle is atan(0.28 m / 0.6 m) = 25
        // deg about the front-rear wheel line, data/vehicle.ini) ends
        // upside down with its CG under the terrain's surface and drives on
        // at speed on two wheel points (hill-crater and random-2 obeying on
        // main: up . n = -1 from 5.6 s and 3.5 s), off its path and off the
        // terrain, where the sensor has nothing to measure and the governor
        // stops it on stale terrain. Past 60 deg it does not come back:
        // the run ends, its metrics are those up to here, the lap is inf
        // and the summary says rolled=1 (docs/results.md 9.8).
        {
            constexpr double kRollCos = 0.5;  // cos 60 deg
            const bumpsim::Vec3 up = plant.up(), n = ground.normal(c.x, c.y);
            if (up.x * n.x + up.y * n.y + up.z * n.z < kRollCos) {
                rolled = true;
                rolled_t = now * 1e-6;
                rolled_s = fol.s_h;
                break;
            }
        }
        if (obs_prev && settled && v_fwd > 0.5 && a.dob_hz > 0.0) {
            dob.update((v_fwd - vf_prev) / kTick, f_mean_prev, 0.5 * kG0 * (gz_prev + f.z));
        }
        fsa_vehicle_state st;
        st.stamp_us = now;
        st.x_m = c.x;
        st.y_m = c.y;
        st.psi_rad = psi;
        st.speed_mps = v;
        st.yaw_rate_rps = plant.yaw_rate();

        // Sensor and planner, then the governor and its frame(s).
        if (now % sensor_us == 0 && !(now * 1e-6 >= a.gap_from && now * 1e-6 < a.gap_to)) {
            sensor.sense(truth, gc.cell_m, c.x, c.y, a.sensor_range, a.noise, a.seed, now, &tile);
            (void)link->tile(tile);
        }
        if (a.plan && now % 200000 == 0) {
            (void)link->plan(plan_xy.data(), plan_ahead(sp, fol.s_h, plan_xy.data()), now);
        }
        drive::Pose pose;
        pose.stamp_us = now;
        pose.x = c.x;
        pose.y = c.y;
        pose.z = c.z;
        pose.psi = psi;
        pose.pitch = -std::asin(std::fmax(-1.0, std::fmin(1.0, f.z)));
        pose.speed = v;
        pose.yaw_rate = st.yaw_rate_rps;
        if (!link->tick(pose, now, &tk)) {
            std::fprintf(stderr, "fsa-drive: %s\n", link->error().c_str());
            return 1;
        }
        const fsa_cap_msg &go = tk.verdict;
        for (const drive::Frame &fb : tk.frames) {
            // Obeyed --latency-ms after the governor's tick that sent it.
            // In process the tick's pose is its own; the daemon's tick sees
            // the pose of the tick before (a pose reaches it after its tick
            // at the same time), which its prediction covers: it predicts
            // from the pose's stamp to its tick + actuation latency.
            InFlight fr;
            fr.due_us = fb.t_us + lat_us;
            std::memcpy(fr.data, fb.data, sizeof fr.data);
            if (rng.uniform() >= a.drop) {
                bus.push_back(fr);
            } else {
                ++lost;
            }
        }
        const bool stop_now = (go.flags & FSA_GOV_F_STOP) != 0;
        stop_ticks += stop_now;
        stops += stop_now && !was_stop;
        if (stop_now && !was_stop) {
            ++reasons[go.reason <= FSA_REASON_LAST ? go.reason : FSA_REASON_LAST + 1];
        }
        was_stop = stop_now;

        // Frames due by now reach the controller.
        size_t kept = 0;
        bool received = false;
        for (size_t i = 0; i < bus.size(); ++i) {
            if (bus[i].due_us <= now) {
                rx.frame(bus[i].data, now);
                received = true;
            } else {
                bus[kept++] = bus[i];
            }
        }
        bus.resize(kept);
        if (!received) {
            rx.none(now);
        }

        // The controller: min(v_desired, cap) inside the frame's interval.
        const char *mode = "track";
        bool over = false;  // braking at an OVERSPEED frame's sdd_min
        if (a.ignore_cap) {
            a_cmd = std::fmax(-a_lim, std::fmin(a_lim, (v_des - v) / 0.5));
            mode = "ignore";
        } else if (!rx.have) {
            a_cmd = a_stop;  // no frame yet: stand (the brakes hold it)
            mode = "wait";
        } else if (!rx.fresh(now, timeout_us)) {
            a_cmd = a_stop;
            timeouts += !in_timeout;
            mode = "timeout";
        } else if (rx.msg.flags & FSA_GOV_F_STOP) {
            a_cmd = a_stop;
            mode = "stop";
        } else {
            // Towards the cap with time constant --tau (default one tick:
            // at the cap by the next frame), clamped to the frame's
            // interval: the governor's promise assumes the vehicle is at or
            // below each cap and brakes as the frame demands; a slower
            // tracker lags a falling cap (the braking curve falls at the
            // full deceleration) and leaves the controllable set.
            // An OVERSPEED frame's interval is the braking the FSA allows
            // (governor.h): the vehicle is, or will be when it obeys,
            // outside the controllable set, so it brakes at sdd_min, not in
            // proportion to its excess (0.1 m/s over the cap is only
            // 5 m/s^2 at tau = 20 ms: on the turn after a straight the
            // proportional brake entered the turn 0.6 m/s over its cap).
            // --margin: the frame's bounds shrunk towards 0, never past
            // each other.
            const double want = std::fmin(v_des, rx.msg.cap_mps) * (1.0 - a.margin);
            double lo = rx.msg.sdd_min_mps2, hi = rx.msg.sdd_max_mps2;
            lo = lo < 0.0 ? std::fmin(lo * (1.0 - a.margin), hi) : lo;
            hi = hi > 0.0 ? std::fmax(hi * (1.0 - a.margin), lo) : hi;
            // OVERSPEED is the governor's prediction leaving the
            // controllable set (the worst the FSA admits over the
            // latency): brake at sdd_min while the vehicle itself is over
            // the frame's cap; once at or under it, the interval's braking
            // nearest the cap (its sdd_max), still inside the interval.
            // Braking at sdd_min while under the cap stopped flat-straight's
            // vehicle 0.23 m short of the lap's end once the actuator's lag
            // was compensated (the old rule, every OVERSPEED frame at
            // sdd_min: lap 3.96 s against 3.46).
            over = (rx.msg.flags & FSA_GOV_F_OVERSPEED) && v > want;
            a_cmd = over ? lo : std::fmax(lo, std::fmin(hi, (want - v) / a.tau));
        }
        in_timeout = !a.ignore_cap && rx.have && !rx.fresh(now, timeout_us);

        // The check at the vehicle's own point: the last tick's mean sdd
        // at this tick's sd^2.
        const double sdd = ticks > 0 ? (v - v_prev) / kTick : 0.0;
        // The check's state: the CG's speed (v) and its course
        // (Oracle::check); --heading-state: the heading, as before.
        const double course_chk = a.heading_state || std::hypot(vel.x, vel.y) < 0.5 ? psi : std::atan2(vel.y, vel.x);
        // The course's own curvature over the last tick (the turn of the
        // CG's horizontal velocity per metre), 1/m: on a warped rim the
        // no-slip wheels turn the CG's course at 0.065 1/m on a straight
        // path while the heading turns at 0.007 (hill-crater at 4 m/s), a
        // lateral acceleration of 1 m/s^2 that a stencil turning at the
        // heading's rate (a constant crab) does not have (docs/results.md
        // 9.9). --heading-state or --crab-const: NaN, the heading's.
        // k_turn: the same whatever the check's flags (the course tracker's
        // observer and the kerr_* statistics).
        double k_course = NAN, k_turn = NAN;
        {
            const double vh = std::hypot(vel.x, vel.y), vh0 = std::hypot(vel_tick_prev.x, vel_tick_prev.y);
            if (ticks > 0 && vh > 0.5 && vh0 > 0.5) {
                const double turn = std::atan2(vel_tick_prev.x * vel.y - vel_tick_prev.y * vel.x,
                                               vel_tick_prev.x * vel.x + vel_tick_prev.y * vel.y);
                k_turn = turn / (0.5 * (vh + vh0) * kTick);
            }
            if (!a.heading_state && !a.crab_const) k_course = k_turn;
        }
        const bumpsim::Vec3 vel_prev_k = vel_tick_prev;
        vel_tick_prev = vel;
        if (settled && std::isfinite(k_turn)) {
            const double kp = fol.curvature_at(0.5 * (s_tick_prev + fol.s_h));
            const double e = std::fabs(k_turn - kp);
            if (first_lift_wheel < 0) {
                const double vm = 0.5 * (std::hypot(vel.x, vel.y) + std::hypot(vel_prev_k.x, vel_prev_k.y));
                kerr.push_back(e);
                aerr.push_back(vm * vm * e);
                kexc.push_back(std::fabs(kp) >= 1e-3 ? std::fmax(0.0, (kp > 0.0 ? 1.0 : -1.0) * (k_turn - kp)) : e);
            }
            kerr_all_max = std::fmax(kerr_all_max, e);
        }
        s_tick_prev = fol.s_h;
        // acc_out: this tick's sdd came from the interval obeyed over the
        // last tick (iv_*), unchanged for iv_age ticks by then.
        if (iv_age >= kSettleTicks && settled && v > 0.5) {
            ++acc_ticks;
            acc_out += sdd < iv_lo - a.tol_u || sdd > iv_hi + a.tol_u;
        }
        int vm = 0, ve = 0;
        ora_exact.lo = ora_exact.hi = NAN;
        ora_exact.v_top = 0.0;
        if (ticks > 2 && v > 0.05) {
            if (ora_model.check(truth, st, course_chk, sdd, v * v, a.tol_u, a.tol_x, &vm, k_course)) viol_model += vm;
            else ++unchecked;
            if (ora_exact.check(truth, st, course_chk, sdd, v * v, a.tol_u, a.tol_x, &ve, k_course)) {
                viol_exact += ve;
                viol_pre_lift += first_lift_wheel < 0 ? ve : 0;
            }
            else ++unchecked;
        }
        if (csv != nullptr) {
            double nmin = INFINITY;
            for (int w = 0; w < bumpsim::WHEELS; ++w) {
                nmin = std::fmin(nmin, plant.normal(w) / bumpsim::static_normal(pv, w));
            }
            std::fprintf(csv, "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%u,%d,%.4f,%d,%d,%.4f,%s,%.3f,%.3f,%.4f,"
                              "%.4f,%.4f,%.5f,%.5f,%.2f\n",
                         now * 1e-6, fol.s_h, c.x, c.y, v, sdd, go.cap_mps,
                         rx.have ? rx.msg.cap_mps : 0.0, rx.msg.sdd_min_mps2, rx.msg.sdd_max_mps2,
                         (unsigned)go.flags, (int)go.reason, offline_speed_at(off, fol.s_h), vm, ve,
                         nmin, mode, ora_exact.lo, ora_exact.hi, ora_exact.v_top, a_cmd, fol.lat_m,
                         fol.curvature(), v > 0.5 ? st.yaw_rate_rps / v : 0.0, dob.d);
        }
        v_prev = v;
        ++ticks;
        if (fol.s_h >= s_lap) {  // the lap is over (the optimum's time is to the same s)
            lap = now * 1e-6;
            break;
        }

        // The plant over one tick: force for a_cmd along the path (gravity's
        // share along the heading and the observed resistance compensated),
        // steering by pure pursuit (or the CG path tracker).
        {
            const double sp_h = std::hypot(vel.x, vel.y);
            const double b = veh.wheelbase_m - veh.cg_behind_front_m;
            // The CG's course: its velocity's direction when moving, else
            // the heading plus the crab the path's curvature implies.
            const double course = sp_h > 0.5 ? std::atan2(vel.y, vel.x)
                                             : psi + std::asin(std::fmax(-0.9, std::fmin(0.9, b * fol.curvature())));
            steer = a.tracker == TRACK_CG       ? fol.track(veh, course, v)
                    : a.tracker == TRACK_COURSE ? fol.course_track(veh, course, v, a_cmd, steer_wheel, a.track_w, a.track_band,
                                                                   k_turn, a.track_dob)
                                                : fol.pursuit(veh, c.x, c.y, psi, v);
        }
        // The interval this tick obeys (acc_out), and how long it has held.
        {
            const bool tracking = std::strcmp(mode, "track") == 0;
            const double lo = tracking ? rx.msg.sdd_min_mps2 : NAN, hi = tracking ? rx.msg.sdd_max_mps2 : NAN;
            const bool same = tracking && std::fabs(lo - fr_lo) <= 0.01 && std::fabs(hi - fr_hi) <= 0.01;
            iv_age = same ? iv_age + 1 : (tracking ? 1 : 0);
            fr_lo = iv_lo = lo;
            fr_hi = iv_hi = hi;
            // Over an OVERSPEED frame's cap the controller brakes at its
            // sdd_min: its target is that point, not the interval.
            if (tracking && over) iv_hi = iv_lo;
        }
        if (a_cmd < 0.0) {  // braking ends at rest (and holds there: never pushes backwards)
            a_cmd = std::fmax(a_cmd, -v_fwd / kTick);
        }
        const double force_target = pv.mass * (a_cmd + kG0 * f.z) + dob.d;
        // Actuator-lag compensation (--no-lead: off): the command that takes
        // the first-order actuator (the controller's model of it, time
        // constant --actuator-ms, known output `force`) to the target force
        // by the end of the tick, F + (F_t - F) / (1 - exp(-T / tau)) (2.05 x
        // the step at 30 ms), bounded by the actuator's range m g0 (mu_x +
        // |f_z|); the output moves monotonically from F to F_t and does not
        // overshoot. Without it the lag leaves 51 % of a step after one tick,
        // 26 % after two: an interval that steps from braking at -7.4 to
        // -0.7 m/s^2 was missed by 3 - 6 m/s^2 for 40 ms, while the terrain's
        // FSA had narrowed to what the new frame said (random-1, the crest).
        double force_cmd = force_target;
        if (a.lead && a.actuator_ms > 0.0) {
            const double gain = 1.0 / (1.0 - std::exp(-kTick / (a.actuator_ms * 1e-3)));
            const double range = pv.mass * kG0 * (veh.mu_x + std::fabs(f.z));
            force_cmd = std::fmax(-range, std::fmin(range, force + (force_target - force) * gain));
        }
        const bool observable = v_fwd > 0.5 && (std::strcmp(mode, "track") == 0 || std::strcmp(mode, "ignore") == 0);
        double f_sum = 0.0;
        const double act_alpha = a.actuator_ms > 0.0 ? 1.0 - std::exp(-a.dt / (a.actuator_ms * 1e-3)) : 1.0;
        const double steer_from = steer_wheel;
        for (long k = 0; k < steps_per_tick; ++k) {
            steer_wheel = a.steer_hold ? steer
                                       : steer_from + (steer - steer_from) * (double)(k + 1) / (double)steps_per_tick;
            // The actuator: first order, time constant --actuator-ms (part of
            // the latency the governor must cover).
            // Discretised exactly (1 - exp(-dt / tau) a step), the model the
            // lag compensation inverts: Euler's dt / tau moved the output 0.2 %
            // further per tick than exp(-T / tau) says (e^-0.6689 against
            // e^-0.6667), so the compensated force overshot its target by 0.23 %
            // of a step (2.3 N on the side slope, past the FSA's edge).
            force += (force_cmd - force) * act_alpha;
            f_sum += force;
            // --resist-n: a resistance at the wheels against forward motion.
            const double net = force - (plant.velocity().x * f.x + plant.velocity().y * f.y +
                                                plant.velocity().z * f.z > 0.05
                                            ? a.resist_n
                                            : 0.0);
            const bumpsim::Vec3 pre_v = plant.velocity(), pre_w = plant.omega(), pre_c = plant.cg();
            vel_hist[(size_t)(step_no++ % kHist)] = pre_v;
            fsa_mat3 pre_R;
            for (int j = 0; j < 3; ++j) {
                const bumpsim::Vec3 e = plant.axis(j);
                pre_R.m[0][j] = e.x;
                pre_R.m[1][j] = e.y;
                pre_R.m[2][j] = e.z;
            }
            plant.step(net, steer_wheel);
            if (settled) {
                plant.observe(net, &outcome);
                if (first_slide < 0 && (outcome.slid_lateral || outcome.slid_long)) {
                    first_slide = outcome.slid_long ? 1 : 0;
                    first_slide_s = now * 1e-6 + (double)(k + 1) * a.dt;
                }
                for (int w = 0; first_lift_wheel < 0 && w < bumpsim::WHEELS; ++w) {
                    if (outcome.lifted[w]) {
                        first_lift_wheel = w;
                        first_lift_s = now * 1e-6 + (double)(k + 1) * a.dt;
                    }
                }
            }
            const double t_step = now * 1e-6 + (double)(k + 1) * a.dt;
            if (step_csv != nullptr && t_step >= a.step_from && t_step <= a.step_to) {
                const bumpsim::Vec3 sv = plant.velocity(), sf = plant.forward(), sc = plant.cg();
                // The exact model's slice at this step's state (the tick's
                // check, Oracle::check, at sd^2 itself: tol_x 0).
                fsa_vehicle_state ss;
                ss.stamp_us = now;
                ss.x_m = sc.x;
                ss.y_m = sc.y;
                ss.psi_rad = std::atan2(sf.y, sf.x);
                ss.speed_mps = a.heading_state ? sv.x * sf.x + sv.y * sf.y + sv.z * sf.z
                                               : ground_plane_speed(sv, plant.up());
                ss.yaw_rate_rps = plant.yaw_rate();
                const double chi = a.heading_state || std::hypot(sv.x, sv.y) < 0.5 ? ss.psi_rad : std::atan2(sv.y, sv.x);
                int dummy = 0;
                // --step-course: the stencil along the CG's own course
                // curvature, from its horizontal acceleration over the last
                // kHist steps.
                double kcs = NAN;
                if (a.step_course && step_no > kHist) {
                    const bumpsim::Vec3 v0 = vel_hist[(size_t)(step_no % kHist)];
                    const double T = (double)(kHist - 1) * a.dt, axh = (sv.x - v0.x) / T, ayh = (sv.y - v0.y) / T;
                    const double vh = std::hypot(sv.x, sv.y);
                    kcs = vh > 0.5 ? (sv.x * ayh - sv.y * axh) / (vh * vh * vh) : NAN;
                }
                if (ora_exact.check(truth, ss, chi, 0.0, ss.speed_mps * ss.speed_mps, 0.0, 0.0, &dummy, kcs) != 1) {
                    ora_exact.lo = ora_exact.hi = NAN;
                }
                std::fprintf(step_csv, "%.5f,%.2f,%.2f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%.3f,%.3f",
                             t_step, force_cmd, net, steer_wheel,
                             sv.x * sf.x + sv.y * sf.y + sv.z * sf.z,
                             plant.normal(0) / bumpsim::static_normal(pv, 0),
                             plant.normal(1) / bumpsim::static_normal(pv, 1),
                             plant.normal(2) / bumpsim::static_normal(pv, 2),
                             (outcome.lifted[0] ? 1 : 0) | (outcome.lifted[1] ? 2 : 0) | (outcome.lifted[2] ? 4 : 0),
                             ora_exact.lo, ora_exact.hi);
                // The loads the rigid body's motion needs (solve_loads):
                // A the plant's contacts and accelerations (gives the
                // plant's loads back), B the model's pose and motion at the
                // plant's state (pose, t u + k x, W_s u + W_ss x, W_s sd),
                // C the model's pose with the plant's accelerations, D the
                // plant's contacts with the model's motion.
                const fsa_path_point &mp = ora_exact.pt;
                const double inv_dt = 1.0 / a.dt;
                const fsa_vec3 ap = fsa_v3_scale(fsa_v3_sub(v3(sv), v3(pre_v)), inv_dt);
                const fsa_vec3 alp = fsa_v3_scale(fsa_v3_sub(v3(plant.omega()), v3(pre_w)), inv_dt);
                const double u = fsa_v3_dot(ap, mp.t), xx = ss.speed_mps * ss.speed_mps;
                const fsa_vec3 am = fsa_v3_add(fsa_v3_scale(mp.t, u), fsa_v3_scale(mp.k, xx));
                const fsa_vec3 alm = mat_vec(mp.pose.R, fsa_v3_add(fsa_v3_scale(mp.w_s, u), fsa_v3_scale(mp.w_ss, xx)));
                const fsa_vec3 wm = mat_vec(mp.pose.R, fsa_v3_scale(mp.w_s, ss.speed_mps));
                LoadGeom gp, gm;
                fsa_vec3 P[3];
                for (int w = 0; w < 3; ++w) {
                    gp.r[w] = fsa_v3_sub(v3(plant.contact(w)), v3(pre_c));
                    gp.n[w] = v3(plant.contact_normal(w));
                    gp.l[w] = v3(plant.rolling(w));
                    P[w] = fsa_v3_scale(gp.l[w], net * plant.share(w));
                    gm.r[w] = fsa_v3_sub(mp.pose.contact[w], mp.pose.c);
                    gm.n[w] = mp.pose.normal[w];
                    gm.l[w] = gp.l[w];
                }
                double NA[3] = {NAN, NAN, NAN}, NB[3] = {NAN, NAN, NAN}, NC[3] = {NAN, NAN, NAN}, ND[3] = {NAN, NAN, NAN};
                double WA[3] = {NAN, NAN, NAN};
                solve_loads(veh, pre_R, gp, P, ap, alp, v3(pre_w), NA, WA);
                solve_loads(veh, mp.pose.R, gm, P, am, alm, wm, NB);
                solve_loads(veh, mp.pose.R, gm, P, ap, alp, v3(pre_w), NC);
                solve_loads(veh, pre_R, gp, P, am, alm, wm, ND);
                double NE[3] = {NAN, NAN, NAN}, NF[3] = {NAN, NAN, NAN};
                solve_loads(veh, mp.pose.R, gm, P, ap, alm, wm, NE);  // plant's linear, model's angular
                solve_loads(veh, mp.pose.R, gm, P, am, alp, v3(pre_w), NF);  // model's linear, plant's angular
                const double roll_p = std::atan2(pre_R.m[2][1], pre_R.m[2][2]), pitch_p = -std::asin(pre_R.m[2][0]);
                const double roll_m = std::atan2(mp.pose.R.m[2][1], mp.pose.R.m[2][2]),
                             pitch_m = -std::asin(mp.pose.R.m[2][0]);
                // body rates: plant R^T w, model W_s sd
                const fsa_vec3 wpb = {pre_R.m[0][0] * pre_w.x + pre_R.m[1][0] * pre_w.y + pre_R.m[2][0] * pre_w.z,
                                      pre_R.m[0][1] * pre_w.x + pre_R.m[1][1] * pre_w.y + pre_R.m[2][1] * pre_w.z,
                                      pre_R.m[0][2] * pre_w.x + pre_R.m[1][2] * pre_w.y + pre_R.m[2][2] * pre_w.z};
                const fsa_vec3 wmb = fsa_v3_scale(mp.w_s, ss.speed_mps);
                std::fprintf(step_csv, ",%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f",
                             roll_p, pitch_p, roll_m, pitch_m, wpb.x, wpb.y, wpb.z, wmb.x, wmb.y, wmb.z,
                             alp.x, alp.y, alp.z, alm.x, alm.y, alm.z, pre_c.z - mp.pose.c.z);
                for (int w = 0; w < 3; ++w) {
                    const double sn = bumpsim::static_normal(pv, w);
                    const bumpsim::Vec3 q = plant.contact(w);
                    std::fprintf(step_csv, ",%.4f,%.4f,%.4f,%.4f,%.5f,%.4f", NA[w] / sn, NB[w] / sn, NC[w] / sn, ND[w] / sn,
                                 q.z - ground.z(q.x, q.y),
                                 fsa_v3_norm(fsa_v3_sub(v3(q), mp.pose.contact[w])));
                }
                const fsa_mat3 &Rm = mp.pose.R;
                auto body = [&](const fsa_vec3 &v) {
                    return fsa_vec3{Rm.m[0][0] * v.x + Rm.m[1][0] * v.y + Rm.m[2][0] * v.z,
                                    Rm.m[0][1] * v.x + Rm.m[1][1] * v.y + Rm.m[2][1] * v.z,
                                    Rm.m[0][2] * v.x + Rm.m[1][2] * v.y + Rm.m[2][2] * v.z};
                };
                const fsa_vec3 apb = body(ap), amb = body(am);
                std::fprintf(step_csv, ",%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f",
                             u, ss.speed_mps, NE[0] / bumpsim::static_normal(pv, 0), NE[1] / bumpsim::static_normal(pv, 1),
                             NE[2] / bumpsim::static_normal(pv, 2), NF[0] / bumpsim::static_normal(pv, 0),
                             NF[1] / bumpsim::static_normal(pv, 1), NF[2] / bumpsim::static_normal(pv, 2),
                             apb.x, apb.y, apb.z, amb.x, amb.y, amb.z, ss.yaw_rate_rps / std::fmax(0.5, ss.speed_mps),
                             fol.lat_m, fol.curvature(), chi - ss.psi_rad);
                for (int w = 0; w < 3; ++w) {  // the plant's lateral rows: W / (mu_y N), |.| 1 at the limit
                    std::fprintf(step_csv, ",%.4f", NA[w] > 1.0 ? WA[w] / (veh.mu_y * NA[w]) : NAN);
                }
                for (int w = 0; w < 3; ++w) std::fprintf(step_csv, ",%.5f", plant.lateral_slip(w));
                // The rear lateral rows' angle, rad: 0 on a plane (the fixed
                // rear axle's two rows redundant), > 0 where the ground twists
                // between the rear contacts (the rows conflict: a rear wheel
                // must slip sideways for the body to move).
                {
                    const fsa_vec3 wl = fsa_v3_cross(gp.n[1], gp.l[1]), wr = fsa_v3_cross(gp.n[2], gp.l[2]);
                    std::fprintf(step_csv, ",%.5f", std::acos(std::fmax(-1.0, std::fmin(1.0, fsa_v3_dot(wl, wr)))));
                }
                std::fprintf(step_csv, "\n");
            }
        }
        f_mean_prev = f_sum / (double)steps_per_tick;
        vf_prev = v_fwd;
        gz_prev = f.z;
        obs_prev = observable;
        // Observed from the first tick at which every wheel carries 5 % of
        // its static load: the plant is placed at the path's start and
        // drops onto its contacts (on a random scene's hill the last wheel
        // touched down at 80 ms, after the 50 ms this used to wait, and the
        // drop counted as a lift-off at rest).
        for (int w = 0; !settled && w < bumpsim::WHEELS; ++w) {
            if (plant.normal(w) < 0.05 * bumpsim::static_normal(pv, w)) break;
            settled = w == bumpsim::WHEELS - 1;
        }
        worst_x = std::fmax(worst_x, fol.s_h);
    }
    if (csv != nullptr) {
        std::fclose(csv);
    }
    if (step_csv != nullptr) {
        std::fclose(step_csv);
    }
    int lifted = 0;
    double n_min = INFINITY;
    for (int w = 0; w < bumpsim::WHEELS; ++w) {
        lifted += outcome.lifted[w];
        n_min = std::fmin(n_min, outcome.n_min[w]);
    }
    const bool slid = outcome.slid_lateral || outcome.slid_long;
    // The curvature error's median, 99th percentile (nearest rank) and max.
    std::sort(kerr.begin(), kerr.end());
    std::sort(aerr.begin(), aerr.end());
    std::sort(kexc.begin(), kexc.end());
    auto rank = [](const std::vector<double> &x, double q) {
        return x.empty() ? NAN : x[(size_t)std::fmin((double)x.size() - 1.0, std::ceil(q * (double)x.size()) - 1.0)];
    };
    std::string why;
    for (int r = 0; r <= FSA_REASON_LAST + 1; ++r) {
        if (reasons[r] > 0) {
            char b[32];
            std::snprintf(b, sizeof b, "%s%d:%ld", why.empty() ? "" : "/", r, reasons[r]);
            why += b;
        }
    }
    std::printf("drive=%s mode=%s plan=%d noise=%g noise_model=%s seed=%llu latency_ms=%g gov_latency_ms=%g "
                "viol_model=%ld viol_exact=%ld unchecked=%ld lifted_wheels=%d n_min=%.3f "
                "slid=%d friction_use=%.3f stops=%ld stop_ticks=%ld stop_reasons=%s timeouts=%ld "
                "frames_lost=%ld bad_frames=%ld dist_m=%.3f lap_s=%.3f opt_s=%.3f ratio=%.3f ticks=%ld",
                a.name, a.ignore_cap ? "ignore" : "obey", a.plan ? 1 : 0, a.noise,
                a.noise_model == NOISE_FUSED ? "fused" : a.noise_model == NOISE_UNDECLARED ? "undeclared" : "map",
                (unsigned long long)a.seed, a.latency_ms, gov_lat_ms, viol_model, viol_exact,
                unchecked, lifted, n_min, slid ? 1 : 0, outcome.friction_use, stops, stop_ticks,
                why.empty() ? "none" : why.c_str(), timeouts, lost, rx.bad, worst_x, lap, t_opt,
                lap / t_opt, ticks);
    // The receiver's view (frames it would not use: the first, repeats,
    // out of sequence, bad) and the link's.
    // The controller: the observer's last estimate (N), and how often the
    // plant's acceleration missed a frame's interval that had held 100 ms.
    // rolled: the plant rolled over at t = rolled_t_s, s = rolled_s_m (the run ended there).
    std::printf(" unusable_frames=%ld dob_n=%.2f acc_out=%ld acc_ticks=%ld tracker=%s first_lift_s=%.4f first_lift_wheel=%d "
                "first_slide_s=%.4f first_slide=%s viol_pre_lift=%ld rolled=%d rolled_t_s=%.3f rolled_s_m=%.3f%s",
                rx.unusable, dob.d, acc_out, acc_ticks, kTrackerName[a.tracker], first_lift_s,
                first_lift_wheel, first_slide_s, first_slide < 0 ? "none" : first_slide ? "long" : "lateral",
                viol_pre_lift, rolled ? 1 : 0, rolled_t, rolled_s, link->summary().c_str());
    // The tracking's course-curvature error |k_course - k_path| (1/m) over
    // the settled, moving ticks before the first lift-off: median, p99,
    // max, their number; and the max over every tick. aerr_*: the same
    // ticks' v^2 |k_course - k_path| (m/s^2), p99 and max; kexc_*: the
    // excess curvature in the turn's direction (1/m), p99 and max.
    std::printf(" kerr_med=%.4f kerr_p99=%.4f kerr_max=%.4f kerr_n=%zu kerr_all_max=%.4f aerr_p99=%.3f aerr_max=%.3f"
                " kexc_p99=%.4f kexc_max=%.4f\n",
                rank(kerr, 0.5), rank(kerr, 0.99), kerr.empty() ? NAN : kerr.back(), kerr.size(), kerr_all_max,
                rank(aerr, 0.99), aerr.empty() ? NAN : aerr.back(), rank(kexc, 0.99), kexc.empty() ? NAN : kexc.back());
    std::free(cells);
    std::free(xy);
    return 0;
}
