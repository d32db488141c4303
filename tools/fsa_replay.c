/* fsa-replay: run the governor's control loop over a recorded LCM log, on
 * log time, through LCM's eventlog API. Writes a status CSV and the CAN
 * frames the daemon would have sent, as a candump-format log. The same log
 * gives byte-identical output every time: the clock is the events' own
 * timestamps and nothing else varies. See --help. */
#define _POSIX_C_SOURCE 200809L

#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fsa_candump.h"
#include "fsa_daemon_config.h"
#include "fsa_loop.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: fsa-replay LOG --config FILE [--status-csv F] [--candump F] [--can-if NAME]\n"
            "\n"
            "Replays LOG (an LCM log, e.g. from lcm-logger or fsa-scene-log) through the\n"
            "governor's control loop on log time: each message's own utime (as\n"
            "fsa-governor --clock log), for other channels the event timestamp.\n"
            "  --config FILE    the daemon configuration (see fsa-governor --help)\n"
            "  --status-csv F   one row per control tick (default: stdout); columns\n"
            "                   t_us,cap,sdd_min,sdd_max,binding_s,binding_plane,reason,\n"
            "                   flags,n_points,poses,tiles,paths,rejected (binding_plane: 0 pitch,\n"
            "                   1 roll, 2 yaw of the quasi3d model, 3 the exact3d model, -1 none;\n"
            "                   the model is the config's [vehicle] model)\n"
            "  --candump F      the CAN frames, candump -l format\n"
            "  --can-if NAME    interface name written in the candump log (default: the\n"
            "                   config's [can] interface, else can0)\n"
            "  --help           this text\n"
            "Exit status: 0 done, 2 bad usage/config/log.\n");
}

static void write_row(FILE *f, const fsa_loop_tick_out *o)
{
    const fsa_lcm_governor_status_t *s = &o->status;
    long rej = 0;
    int k;
    for (k = 0; k < 16; ++k) {
        rej += s->rejected[k];
    }
    fprintf(f, "%lld,%.6f,%.6f,%.6f,%.4f,%d,%d,%d,%d,%d,%d,%d,%ld\n", (long long)o->t_us, s->cap,
            s->sdd_min, s->sdd_max, s->binding_s, s->binding_plane, s->reason, s->flags,
            (int)o->gov.n_points, s->accepted[0], s->accepted[1], s->accepted[2], rej);
}

typedef struct outputs {
    FILE *csv, *candump;
    const char *ifname;
    uint32_t can_id;
} outputs;

static void emit(const outputs *out, const fsa_loop_tick_out *o)
{
    write_row(out->csv, o);
    if (o->frame_due && out->candump != NULL) {
        char line[128];
        fsa_candump_format(line, sizeof line, o->t_us, out->ifname, out->can_id, o->frame, 8);
        fputs(line, out->candump); /* the line ends with its newline */
    }
}

static int channel_kind(const fsa_daemon_config *c, const char *ch)
{
    if (strcmp(ch, c->pose_channel) == 0) {
        return FSA_LCM_POSE;
    }
    if (strcmp(ch, c->tile_channel) == 0) {
        return FSA_LCM_TILE;
    }
    if (strcmp(ch, c->path_channel) == 0) {
        return FSA_LCM_PATH;
    }
    return -1;
}

/* Run every tick due up to time t. */
static void ticks_until(fsa_loop *l, int64_t t, const outputs *out)
{
    fsa_loop_tick_out o;
    while (l->next_tick_us <= t) {
        fsa_loop_tick(l, l->next_tick_us, &o);
        emit(out, &o);
    }
}

static int replay(lcm_eventlog_t *log, fsa_daemon_config *cfg, fsa_lcm_node *node,
                  const outputs *out)
{
    fsa_loop loop;
    lcm_eventlog_event_t *ev;
    int started = 0;
    int64_t last = 0;
    fprintf(out->csv, "t_us,cap,sdd_min,sdd_max,binding_s,binding_plane,reason,flags,n_points,"
                      "poses,tiles,paths,rejected\n");
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        int kind = channel_kind(cfg, ev->channel);
        /* Log time: a message's own utime (as fsa-governor --clock log sees
         * it), else the event's timestamp; never backwards. */
        int64_t t = kind >= 0 ? fsa_loop_peek_utime(ev->data, ev->datalen) : -1;
        t = t > 0 ? t : ev->timestamp;
        t = t > last ? t : last;
        if (!started) {
            fsa_loop_init(&loop, cfg, node, t);
            started = 1;
        }
        ticks_until(&loop, t, out);
        if (kind >= 0) {
            (void)fsa_lcm_node_handle(node, (fsa_lcm_kind)kind, ev->data, ev->datalen, t);
        }
        last = t;
        lcm_eventlog_free_event(ev);
    }
    if (started) {
        ticks_until(&loop, last, out);
    }
    fprintf(stderr, "fsa-replay: %llu ticks, %llu frames\n", started ? (unsigned long long)loop.ticks : 0ULL,
            started ? (unsigned long long)loop.frames : 0ULL);
    return started ? 0 : -1;
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *config = NULL, *csv = NULL, *candump = NULL, *ifname = NULL;
    fsa_daemon_config cfg;
    fsa_file_error err;
    fsa_lcm_node *node;
    lcm_eventlog_t *log;
    outputs out;
    int i, rc;
    for (i = 1; i < argc; ++i) {
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
            continue;
        } else if (v == NULL) {
            fprintf(stderr, "fsa-replay: %s needs a value (see --help)\n", argv[i]);
            return 2;
        } else if (strcmp(argv[i], "--config") == 0) {
            config = v;
        } else if (strcmp(argv[i], "--status-csv") == 0) {
            csv = v;
        } else if (strcmp(argv[i], "--candump") == 0) {
            candump = v;
        } else if (strcmp(argv[i], "--can-if") == 0) {
            ifname = v;
        } else {
            fprintf(stderr, "fsa-replay: unknown option %s (see --help)\n", argv[i]);
            return 2;
        }
        ++i;
    }
    if (log_path == NULL || config == NULL) {
        fprintf(stderr, "fsa-replay: LOG and --config FILE are required (see --help)\n");
        return 2;
    }
    if (fsa_daemon_config_read(config, &cfg, &err) != FSA_FILE_OK) {
        fprintf(stderr, "fsa-replay: %s:%d: %s\n", err.file, err.line, err.msg);
        return 2;
    }
    if ((log = lcm_eventlog_create(log_path, "r")) == NULL) {
        fprintf(stderr, "fsa-replay: %s: cannot open as an LCM log\n", log_path);
        return 2;
    }
    memset(&out, 0, sizeof out);
    out.csv = csv ? fopen(csv, "w") : stdout;
    out.candump = candump ? fopen(candump, "w") : NULL;
    out.ifname = ifname ? ifname : (cfg.can_interface[0] ? cfg.can_interface : "can0");
    out.can_id = (uint32_t)cfg.can_id;
    node = malloc(sizeof *node);
    if (out.csv == NULL || (candump && out.candump == NULL) || node == NULL ||
        fsa_lcm_node_init(node, &cfg.node) != FSA_OK) {
        fprintf(stderr, "fsa-replay: cannot open the outputs or set up the governor\n");
        free(node);
        return 2;
    }
    rc = replay(log, &cfg, node, &out);
    lcm_eventlog_destroy(log);
    if (out.csv != stdout) {
        fclose(out.csv);
    }
    if (out.candump) {
        fclose(out.candump);
    }
    free(node);
    if (rc != 0) {
        fprintf(stderr, "fsa-replay: %s: no events\n", log_path);
        return 2;
    }
    return 0;
}
