// fsa-drive's links to the governor (tools/drive_link.h): in process, and
// the daemon over LCM with its frames back over candump or SocketCAN.
#include "drive_link.h"

extern "C" {
#include <lcm/lcm.h>

#include "fsa_can.h"
#include "fsa_candump.h"
#include "fsa_lcm_governor_status_t.h"
#include "fsa_lcm_heightmap_tile_t.h"
#include "fsa_lcm_planned_path_t.h"
#include "fsa_lcm_pose_t.h"
}

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace drive {
namespace {

// ---- In process ---------------------------------------------------------

class InProcess : public CapSource {
public:
    std::unique_ptr<fsa_governor> gov{new fsa_governor};
    uint8_t counter = 0;

    int32_t piece = 0;  // > 0: the tile ingested in pieces of piece x piece cells
    std::vector<float> ph, pv;

    bool tile(const Tile &t) override
    {
        (void)fsa_terrain_recenter(&gov->map, t.cx, t.cy);
        const int32_t P = piece > 0 ? piece : std::max(t.nx, t.ny);
        // In pieces as the daemon receives them (drive_link's publish_tile:
        // row by row of pieces, a piece without a measured cell skipped).
        for (int32_t j0 = 0; j0 < t.ny; j0 += P) {
            for (int32_t i0 = 0; i0 < t.nx; i0 += P) {
                fsa_tile tile{};
                tile.nx = std::min(P, t.nx - i0);
                tile.ny = std::min(P, t.ny - j0);
                tile.cell_m = t.cell_m;
                tile.x0_m = t.x0_m + i0 * t.cell_m;
                tile.y0_m = t.y0_m + j0 * t.cell_m;
                tile.stamp_us = t.stamp_us;
                ph.resize((size_t)tile.nx * (size_t)tile.ny);
                pv.resize(ph.size());
                int known = 0;
                for (int32_t j = 0; j < tile.ny; ++j) {
                    for (int32_t i = 0; i < tile.nx; ++i) {
                        const size_t s = (size_t)(i0 + i) + (size_t)t.nx * (size_t)(j0 + j);
                        ph[(size_t)i + (size_t)tile.nx * (size_t)j] = t.h[s];
                        pv[(size_t)i + (size_t)tile.nx * (size_t)j] = t.var[s];
                        known += !std::isnan(t.h[s]);
                    }
                }
                if (known == 0) continue;
                tile.h = ph.data();
                tile.var = pv.data();
                int32_t w = 0;
                (void)fsa_governor_ingest(gov.get(), &tile, &w);
            }
        }
        return true;
    }
    bool plan(const double *xy, int n, int64_t) override
    {
        (void)fsa_governor_set_plan(gov.get(), xy, n);
        return true;
    }
    bool tick(const Pose &p, int64_t now_us, Tick *out) override
    {
        fsa_vehicle_state st;
        st.stamp_us = p.stamp_us;
        st.x_m = p.x;
        st.y_m = p.y;
        st.psi_rad = p.psi;
        st.speed_mps = p.speed;
        st.yaw_rate_rps = p.yaw_rate;
        fsa_governor_output go;
        (void)fsa_governor_update(gov.get(), &st, now_us, &go);
        fsa_cap_msg &m = out->verdict;
        m = fsa_governor_cap_msg(&go);
        Frame f;
        f.t_us = now_us;
        f.pose_us = p.stamp_us;
        (void)fsa_capframe_encode(&m, counter, FSA_CAPFRAME_DEFAULT_DATA_ID, f.data, nullptr);
        counter = fsa_capframe_next_counter(counter);
        out->frames.assign(1, f);
        return true;
    }
};

// ---- The daemon -----------------------------------------------------------

int64_t mono_us()
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

// The daemon's configuration for gc (every key the governor reads, doubles
// to 17 digits: the daemon's governor is configured as the in-process one).
bool write_config(const char *path, const fsa_governor_config &gc, const char *can_if)
{
    FILE *f = std::fopen(path, "w");
    if (f == nullptr) return false;
    const fsa_vehicle &v = gc.vehicle;
    const fsa_vehicle_model &m = v.model;
    std::fprintf(f, "; written by fsa-drive --daemon\n[vehicle]\nmass = %.17g\nwheelbase = %.17g\n"
                    "track = %.17g\ncg_behind_front = %.17g\ncg_height = %.17g\nixx = %.17g\n"
                    "iyy = %.17g\nizz = %.17g\nmu_x = %.17g\nmu_y = %.17g\nv_max = %.17g\n"
                    "wheel_radius = %.17g\nload_reserve = %.17g\n",
                 v.mass_kg, v.wheelbase_m, v.track_m, v.cg_behind_front_m, v.cg_height_m, v.ixx_kgm2,
                 v.iyy_kgm2, v.izz_kgm2, v.mu_x, v.mu_y, v.v_max_mps, v.wheel_radius_m,
                 v.load_reserve);
    if (m.kind == FSA_MODEL_EXACT3D) {
        std::fprintf(f, "model = exact3d\ncontacts = %s\nfriction = %s\nfriction_sides = %d\ngyroscopic = %d\n",
                     m.contacts == FSA_CONTACTS_FOUR ? "four" : "tricycle",
                     m.friction == FSA_X3_CIRCUMSCRIBED ? "circumscribed" : "inscribed",
                     (int)m.friction_sides, (int)m.gyroscopic);
    }
    std::fprintf(f, "[map]\nnx = %d\nny = %d\ncell_m = %.17g\n[window]\nstep_m = %.17g\n"
                    "horizon_m = %.17g\nmax_points = %d\nx_end_m2ps2 = %.17g\n[limits]\n"
                    "pose_max_age_ms = %.17g\nterrain_max_age_ms = %.17g\n[control]\nrate_hz = 50\n"
                    "actuation_latency_ms = %.17g\n[lcm]\npose_channel = FSA_POSE\n"
                    "tile_channel = FSA_TILE\npath_channel = FSA_PATH\nstatus_channel = FSA_STATUS\n"
                    "[can]\nid = 0x3A0\ndata_id = 0x%X\nperiod_ms = 20\n",
                 (int)gc.map_nx, (int)gc.map_ny, gc.cell_m, gc.step_m, gc.horizon_m, (int)gc.max_points,
                 gc.x_end_m2ps2, gc.pose_max_age_us / 1000.0, gc.terrain_max_age_us / 1000.0,
                 gc.actuation_latency_us / 1000.0, (unsigned)FSA_CAPFRAME_DEFAULT_DATA_ID);
    if (can_if != nullptr) {
        std::fprintf(f, "interface = %s\n", can_if);
    }
#if FSA_GOV_CONDITION
    std::fprintf(f, "[window]\npath_curvature_tol = %.17g\n", gc.path_curvature_tol_m1);
#endif
#if FSA_GOV_HOLD_ROBUST
    std::fprintf(f, "[control]\nhold_ms = %.17g\n", gc.hold_us / 1000.0);
#endif
    return std::fclose(f) == 0;
}

class Daemon : public CapSource {
public:
    DaemonOptions o;
    std::string dir, cfg, fifo, url;
    pid_t pid = -1;
    lcm_t *lcm = nullptr;
    fsa_lcm_governor_status_t_subscription_t *sub = nullptr;
    std::deque<fsa_lcm_governor_status_t> status;  // received, not yet consumed
    int fd = -1;                 // the daemon's candump FIFO
    int can_fd = -1;             // the CAN receive socket (--can-if)
    std::deque<Frame> own, bus;  // --can-if: candump lines and bus frames not yet compared
    long mismatches = 0;         // --can-if: bus frames whose payload is not the daemon's own
    std::string line;            // partial candump line
    int64_t frames_read = 0;
    long tiles_sent = 0, poses_sent = 0, paths_sent = 0;
    long tiles_before = 0, poses_before = 0, paths_before = 0;
    fsa_lcm_governor_status_t last{};
    bool have_last = false;
    int64_t slowest_us = 0;      // the longest wait for a tick's answer

    ~Daemon() override
    {
        stop();
        if (sub != nullptr) fsa_lcm_governor_status_t_unsubscribe(lcm, sub);
        if (lcm != nullptr) lcm_destroy(lcm);
        if (fd >= 0) close(fd);
        if (can_fd >= 0) close(can_fd);
        if (!fifo.empty()) unlink(fifo.c_str());
        if (!cfg.empty()) unlink(cfg.c_str());
        if (!dir.empty()) rmdir(dir.c_str());
    }

    int stop()
    {
        int st = 0;
        if (pid > 0) {
            kill(pid, SIGTERM);
            waitpid(pid, &st, 0);
            pid = -1;
            return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        }
        return 0;
    }

    static void on_status(const lcm_recv_buf_t *, const char *, const fsa_lcm_governor_status_t *m,
                          void *user)
    {
        static_cast<Daemon *>(user)->status.push_back(*m);
    }

    bool fail(const std::string &why)
    {
        err_ = why;
        return false;
    }

    bool alive()
    {
        int st;
        if (pid > 0 && waitpid(pid, &st, WNOHANG) == pid) {
            pid = -1;
            return false;
        }
        return pid > 0;
    }

    bool start(const fsa_governor_config &gc)
    {
        char tmpl[] = "/tmp/fsa-drive-XXXXXX";
        if (mkdtemp(tmpl) == nullptr) return fail(std::string("mkdtemp: ") + std::strerror(errno));
        dir = tmpl;
        cfg = dir + "/governor.ini";
        if (!write_config(cfg.c_str(), gc, o.can_if)) return fail("cannot write " + cfg);
        // A sensor tick's tiles are one burst of up to 36 messages of 8 kB
        // (300 kB) to a daemon busy with its tick: beyond the kernel's
        // default socket buffer (rmem_default, 208 kB here), so udpm gets a
        // 4 MB one unless the URL says otherwise (lcm_lost counts losses).
        url = o.lcm_url;
        if (url.compare(0, 7, "udpm://") == 0 && url.find("recv_buf_size") == std::string::npos) {
            url += url.find('?') == std::string::npos ? "?" : "&";
            url += "recv_buf_size=4194304";
        }
        lcm = lcm_create(url.c_str());
        if (lcm == nullptr) return fail(std::string("cannot create LCM for ") + o.lcm_url);
        sub = fsa_lcm_governor_status_t_subscribe(lcm, "FSA_STATUS", on_status, this);
        if (o.can_if != nullptr) {
            // Bound before the daemon starts: it receives the first frame.
            can_fd = fsa_can_rx_open(o.can_if, FSA_CAPFRAME_DEFAULT_CAN_ID);
            if (can_fd < 0) return fail(std::string("CAN ") + o.can_if + ": " + std::strerror(-can_fd));
        }
        // The daemon's candump output, a FIFO (with --can-if: the frames
        // the kernel accepted, compared with those received on the bus).
        fifo = dir + "/candump";
        if (mkfifo(fifo.c_str(), 0600) != 0) return fail("mkfifo " + fifo + ": " + std::strerror(errno));
        pid = fork();
        if (pid < 0) return fail(std::string("fork: ") + std::strerror(errno));
        if (pid == 0) {
            const char *log = o.log != nullptr ? o.log : "/dev/null";
            if (std::freopen(log, "w", stderr) == nullptr || std::freopen("/dev/null", "w", stdout) == nullptr) {
                _exit(126);
            }
            execl(o.exe, o.exe, "--config", cfg.c_str(), "--lcm-url", url.c_str(), "--clock", "sim",
                  "--candump", fifo.c_str(), (char *)nullptr);
            _exit(127);
        }
        // The rendezvous: the daemon opens its candump output after it has
        // subscribed to its channels, so once the FIFO has its writer no
        // message is lost to a daemon not yet listening. A daemon that dies
        // first: the alarm ends the wait.
        struct sigaction sa, old;
        std::memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_alarm;  // no SA_RESTART: open() returns EINTR
        sigemptyset(&sa.sa_mask);
        sigaction(SIGALRM, &sa, &old);
        int e = 0;
        for (int waited = 0; fd < 0 && waited < (int)std::ceil(o.wait_s); ++waited) {
            alarm(1);
            fd = open(fifo.c_str(), O_RDONLY);
            e = errno;
            alarm(0);
            if (fd < 0 && (e != EINTR || !alive())) break;  // an error, or the daemon exited
        }
        sigaction(SIGALRM, &old, nullptr);
        if (fd < 0) {
            return fail(e != EINTR ? "open " + fifo + ": " + std::strerror(e)
                        : pid < 0 ? std::string("the daemon exited at start-up (see --daemon-log)")
                                  : "the daemon did not start within " + std::to_string(o.wait_s) +
                                        " s (see --daemon-log)");
        }
        (void)fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
        return true;
    }

    static void on_alarm(int) {}

    void publish_pose(const Pose &p)
    {
        fsa_lcm_pose_t m = fsa_lcm_pose_t();
        m.utime = o.epoch_us + p.stamp_us;
        m.position[0] = p.x;
        m.position[1] = p.y;
        m.position[2] = p.z;
        // Body-to-world of heading psi and pitch (the plant reports its
        // forward axis only: roll 0); the daemon takes the ZYX yaw.
        const double cy = std::cos(0.5 * p.psi), sy = std::sin(0.5 * p.psi);
        const double cp = std::cos(0.5 * p.pitch), sp = std::sin(0.5 * p.pitch);
        m.orientation[0] = cy * cp;
        m.orientation[1] = -sy * sp;
        m.orientation[2] = cy * sp;
        m.orientation[3] = sy * cp;
        m.speed = p.speed;
        m.yaw_rate = p.yaw_rate;
        fsa_lcm_pose_t_publish(lcm, "FSA_POSE", &m);
        ++poses_sent;
    }

    // Tiles and the plan wait for the tick's pose: the pose goes first, so
    // that the first message places the daemon's map at the vehicle (as
    // the in-process governor's), not at a tile's corner.
    std::vector<Tile> pending_tiles;
    fsa_lcm_heightmap_tile_t tile_msg = fsa_lcm_heightmap_tile_t();  // 8 kB: not on the stack
    std::vector<double> pending_plan;
    int64_t pending_plan_us = -1;

    bool tile(const Tile &t) override
    {
        pending_tiles.push_back(t);
        return true;
    }

    void publish_tile(const Tile &t)
    {
        // The message carries 32 x 32 cells at most: the tile in pieces,
        // each with its cells' variance; pieces without a measured cell
        // are not sent.
        fsa_lcm_heightmap_tile_t &m = tile_msg;
        for (int32_t j0 = 0; j0 < t.ny; j0 += 32) {
            for (int32_t i0 = 0; i0 < t.nx; i0 += 32) {
                m = fsa_lcm_heightmap_tile_t();
                m.utime = o.epoch_us + t.stamp_us;
                m.resolution = t.cell_m;
                m.origin[0] = t.x0_m + i0 * t.cell_m;
                m.origin[1] = t.y0_m + j0 * t.cell_m;
                m.nx = (int16_t)std::min(32, t.nx - i0);
                m.ny = (int16_t)std::min(32, t.ny - j0);
                int known = 0;
                for (int k = 0; k < 1024; ++k) {
                    m.heights[k] = NAN;
                    m.variance[k] = NAN;
                }
                for (int j = 0; j < m.ny; ++j) {
                    for (int i = 0; i < m.nx; ++i) {
                        const size_t s = (size_t)(i0 + i) + (size_t)t.nx * (size_t)(j0 + j);
                        m.heights[i + 32 * j] = t.h[s];
                        m.variance[i + 32 * j] = t.var[s];
                        known += !std::isnan(t.h[s]);
                    }
                }
                if (known > 0) {
                    fsa_lcm_heightmap_tile_t_publish(lcm, "FSA_TILE", &m);
                    ++tiles_sent;
                }
            }
        }
    }

    bool plan(const double *xy, int n, int64_t now_us) override
    {
        pending_plan.assign(xy, xy + 2 * n);
        pending_plan_us = now_us;
        return true;
    }

    void publish_plan(const double *xy, int n, int64_t now_us)
    {
        fsa_lcm_planned_path_t m = fsa_lcm_planned_path_t();
        m.utime = o.epoch_us + now_us;
        m.n = (int16_t)n;
        for (int k = 0; k < n && k < 64; ++k) {
            m.x[k] = xy[2 * k];
            m.y[k] = xy[2 * k + 1];
        }
        fsa_lcm_planned_path_t_publish(lcm, "FSA_PATH", &m);
        ++paths_sent;
    }

    // Frames from the FIFO: complete candump lines into out (t from the
    // line, pose from the matching status).
    int read_candump(std::vector<Frame> *got)
    {
        char buf[4096];
        int n = 0;
        for (;;) {
            const ssize_t r = read(fd, buf, sizeof buf);
            if (r <= 0) break;  // EAGAIN: nothing now; 0: no writer (yet, or gone)
            line.append(buf, (size_t)r);
        }
        size_t at;
        while ((at = line.find('\n')) != std::string::npos) {
            const std::string l = line.substr(0, at + 1);
            line.erase(0, at + 1);
            Frame f;
            int64_t t;
            char ifn[32];
            uint32_t id;
            int dlc;
            if (fsa_candump_parse(l.c_str(), &t, ifn, sizeof ifn, &id, f.data, &dlc) == FSA_CANDUMP_FRAME &&
                dlc == 8) {
                f.t_us = t - o.epoch_us;
                got->push_back(f);
                ++n;
            }
        }
        return n;
    }

    int read_can(std::vector<Frame> *got, int64_t t_us)
    {
        int n = 0;
        for (;;) {
            Frame f;
            uint32_t id;
            int dlc;
            int64_t kt;
            const int r = fsa_can_rx_read(can_fd, &id, f.data, &dlc, &kt);
            if (r <= 0) break;
            if (dlc != 8) continue;
            f.t_us = t_us;  // lock-step: the frame of the tick just answered
            got->push_back(f);
            ++n;
        }
        return n;
    }

    bool tick(const Pose &p, int64_t now_us, Tick *out) override
    {
        const int64_t want = o.epoch_us + now_us, t0 = mono_us();
        const int64_t deadline = t0 + (int64_t)(o.wait_s * 1e6);
        // What the status of this tick has handled: the messages before
        // its pose (the tick runs before its first message is handled).
        poses_before = poses_sent;
        tiles_before = tiles_sent;
        paths_before = paths_sent;
        publish_pose(p);
        for (const Tile &t : pending_tiles) publish_tile(t);
        pending_tiles.clear();
        if (pending_plan_us >= 0) {
            publish_plan(pending_plan.data(), (int)pending_plan.size() / 2, pending_plan_us);
            pending_plan_us = -1;
        }
        out->frames.clear();
        // The daemon's tick at now_us (run on the first message stamped
        // now_us, before it is handled: it sees the pose of the previous
        // tick) answers with its status, then its frame.
        bool got_status = false;
        while (!got_status) {
            if (mono_us() > deadline) {
                return fail("no status from the daemon for the tick at " + std::to_string(now_us) +
                            " us within --wait-s (its messages or ours lost by LCM? a udpm socket "
                            "buffer too small: net.core.rmem_max, README)");
            }
            if (!alive()) return fail("the daemon exited (see --daemon-log)");
            lcm_handle_timeout(lcm, 10);
            while (!status.empty() && status.front().utime < want) status.pop_front();
            if (!status.empty() && status.front().utime == want) {
                last = status.front();
                have_last = true;
                status.pop_front();
                got_status = true;
            } else if (!status.empty()) {
                return fail("the daemon ticked past " + std::to_string(now_us) + " us");
            }
        }
        fsa_cap_msg &m = out->verdict;
        m.cap_mps = last.cap;
        m.sdd_min_mps2 = last.sdd_min;
        m.sdd_max_mps2 = last.sdd_max;
        m.flags = (uint32_t)last.flags;
        m.reason = (uint8_t)last.reason;
        // The frame: every tick's in the candump output (no bus to refuse
        // it); on CAN, the ones the kernel accepted (the status's sent count).
        const int64_t sent = o.can_if != nullptr ? last.can_counters[FSA_LCM_GOVERNOR_STATUS_T_CANC_SENT]
                                                 : frames_read + 1;
        while (frames_read < sent) {
            std::vector<Frame> got, logged;
            const int n = o.can_if != nullptr ? read_can(&got, now_us) : read_candump(&got);
            if (o.can_if != nullptr) {
                (void)read_candump(&logged);
                own.insert(own.end(), logged.begin(), logged.end());
                bus.insert(bus.end(), got.begin(), got.end());
            }
            for (Frame &f : got) {
                f.pose_us = last.pose_utime > 0 ? last.pose_utime - o.epoch_us : f.t_us;
                out->frames.push_back(f);
            }
            frames_read += n;
            if (frames_read >= sent) break;
            if (mono_us() > deadline) return fail("no frame from the daemon for the tick at " + std::to_string(now_us) + " us");
            struct pollfd pfd = {o.can_if != nullptr ? can_fd : fd, POLLIN, 0};
            (void)poll(&pfd, 1, 10);
        }
        if (o.can_if != nullptr) {  // the FIFO drained (the daemon never blocks on it)
            std::vector<Frame> logged;
            (void)read_candump(&logged);
            own.insert(own.end(), logged.begin(), logged.end());
        }
        while (!own.empty() && !bus.empty()) {
            mismatches += std::memcmp(own.front().data, bus.front().data, 8) != 0;
            own.pop_front();
            bus.pop_front();
        }
        slowest_us = std::max(slowest_us, mono_us() - t0);
        return true;
    }

    std::string summary() override
    {
        // Messages lost: published before the last tick and neither
        // accepted nor rejected by then (LCM's UDP: a full socket buffer).
        long handled = 0;
        for (int k = 0; have_last && k < 16; ++k) handled += last.rejected[k];
        long rejected = handled;
        for (int k = 0; have_last && k < 3; ++k) handled += last.accepted[k];
        const long lost = poses_before + tiles_before + paths_before - handled;
        char b[512];
        int n = std::snprintf(b, sizeof b,
                              " link=daemon-%s frames_in=%lld poses=%ld tiles=%ld paths=%ld "
                              "lcm_rejected=%ld lcm_lost=%ld slowest_tick_ms=%.1f",
                              o.can_if != nullptr ? "can" : "candump", (long long)frames_read,
                              poses_sent, tiles_sent, paths_sent, rejected, lost, slowest_us * 1e-3);
        if (o.can_if != nullptr && n > 0 && (size_t)n < sizeof b) {
            // The bus against the daemon's own candump output, frame by frame.
            std::snprintf(b + n, sizeof b - (size_t)n, " bus_mismatch=%ld", mismatches);
        }
        return b;
    }
};

}  // namespace

std::unique_ptr<CapSource> in_process(const fsa_governor_config &gc, double x0, double y0,
                                      std::string *err, int32_t piece)
{
    std::unique_ptr<InProcess> s(new InProcess);
    if (fsa_governor_init(s->gov.get(), &gc, x0, y0) != FSA_OK) {
        *err = "governor configuration rejected";
        return nullptr;
    }
    s->piece = piece;
    return s;
}

std::unique_ptr<CapSource> daemon(const fsa_governor_config &gc, const DaemonOptions &o,
                                  std::string *err)
{
    std::unique_ptr<Daemon> d(new Daemon);
    d->o = o;
    if (!d->start(gc)) {
        *err = d->error();
        return nullptr;
    }
    return d;
}

}  // namespace drive
