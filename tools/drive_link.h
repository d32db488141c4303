// fsa-drive's transport (issue 16 item 1): how the simulated vehicle's
// pose, its sensor's tiles and its planned path reach the governor, and how
// the governor's cap frames come back. One interface, two links:
//  - in process: the governor library called directly, each output encoded
//    as the CAN cap frame (fsa_capframe_encode), as before;
//  - the daemon: fsa-governor started as a child process, fed over LCM
//    (pose_t, heightmap_tile_t with its variance, planned_path_t), its
//    frames read back from its candump output (a FIFO) or from SocketCAN
//    (--can-if, e.g. vcan0 in the HIL VM), its status (governor_status_t)
//    over LCM for the verdict and the pose each frame was computed from.
// The daemon runs on --clock sim: its time is the newest message's stamp,
// so the loop is lock-step and a run is a function of its inputs whatever
// the machine's speed (what still depends on the machine: a message LCM
// drops, counted and reported; a daemon that does not answer within the
// wait, an error).
#ifndef FSA_DRIVE_LINK_H
#define FSA_DRIVE_LINK_H

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include "fsa/capframe.h"
#include "fsa/governor.h"
}

namespace drive {

// A sensor tile on the governor's (world) lattice: heights and their
// variance (m, m^2; NaN: not measured), h[i + nx * j], stamped when
// measured; (cx, cy) is where the sensor was (the in-process map recentres
// there, as a map node would).
struct Tile {
    int32_t nx = 0, ny = 0;
    double cell_m = 0.0, x0_m = 0.0, y0_m = 0.0, cx = 0.0, cy = 0.0;
    int64_t stamp_us = 0;
    std::vector<float> h, var;
};

// The vehicle's measured pose: CG position (m), heading and pitch (rad),
// path speed (m/s, >= 0), yaw rate (rad/s), stamped (us, simulation time).
struct Pose {
    int64_t stamp_us = 0;
    double x = 0.0, y = 0.0, z = 0.0, psi = 0.0, pitch = 0.0, speed = 0.0, yaw_rate = 0.0;
};

// A cap frame as it left the governor: its tick (us), the stamp of the pose
// it was computed from (us; the tick's own time if there was none), its
// payload.
struct Frame {
    int64_t t_us = 0, pose_us = 0;
    uint8_t data[8] = {0};
};

// One control tick's result: the governor's verdict (unrounded, all flag
// bits: for the summary and the CSV, not for the controller) and the frames
// that went on the bus.
struct Tick {
    fsa_cap_msg verdict{};
    std::vector<Frame> frames;
};

class CapSource {
public:
    virtual ~CapSource() = default;
    // The sensor's tile, measured at t.stamp_us. false: the link failed.
    virtual bool tile(const Tile &t) = 0;
    // The planner's path ahead (n vertices xy[2k], xy[2k+1]) at now_us.
    virtual bool plan(const double *xy, int n, int64_t now_us) = 0;
    // The pose at now_us, then the governor's control tick at now_us.
    virtual bool tick(const Pose &p, int64_t now_us, Tick *out) = 0;
    // Why the last call failed.
    const std::string &error() const { return err_; }
    // Extra summary fields (" key=value ..."), after the run.
    virtual std::string summary() { return " link=inproc"; }

protected:
    std::string err_;
};

// The governor library in this process, configured by gc, its map placed
// at (x0, y0); piece > 0: each tile ingested in pieces of piece x piece
// cells, as the daemon receives them over LCM (32: the conditioning of a
// piece reads its neighbours' cells as the map holds them, so the order of
// pieces matters where tiles declare noise). nullptr with *err set if the
// configuration is refused.
std::unique_ptr<CapSource> in_process(const fsa_governor_config &gc, double x0, double y0,
                                      std::string *err, int32_t piece = 0);

struct DaemonOptions {
    const char *exe = nullptr;     // fsa-governor
    const char *lcm_url = nullptr; // e.g. udpm://239.255.76.67:7667?ttl=0
    const char *can_if = nullptr;  // frames from SocketCAN (else the candump FIFO)
    const char *log = nullptr;     // the daemon's stderr (default /dev/null)
    int64_t epoch_us = 1700000000000000LL; // simulation time 0 on the LCM stamps
    double wait_s = 10.0;          // longest wait for one tick's answer, s
};

// fsa-governor started with a configuration equal to gc (written to a
// scratch directory), on --clock sim. nullptr with *err set on failure.
std::unique_ptr<CapSource> daemon(const fsa_governor_config &gc, const DaemonOptions &o,
                                  std::string *err);

}  // namespace drive

#endif
