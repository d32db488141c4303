/* libFuzzer target: the per-point FSA evaluation (src/fsa.c:
 * fsa_eval_point and fsa_eval_point_total) on arbitrary fsa_path_point
 * geometry: a plausible pose of the vehicle (attitude, contacts, normals,
 * tangent, curvature, rates) built from the input's numbers, any field of
 * which may be replaced by NaN, an infinity, a huge or a tiny number or
 * any bit pattern; degenerate poses (coincident contacts, zero normals,
 * vertical contact plane) arise from the same numbers. The vehicle is the
 * default one or a fuzzed one (which fsa_vehicle_validate may reject).
 *
 * Properties: FSA_E_ARG exactly when the vehicle or options are invalid;
 * otherwise DSM, v_const finite and in [0, v_max]; SSM never NaN and >= 0
 * (+inf where only the sdd box bounds it, by design); an empty FSA is reported
 * empty with DSM 0 (and FSA_E_DEGENERATE always empties); every polygon
 * vertex finite; the total of fsa_eval_point_total is the full
 * evaluation's: the same emptiness, vertices and margins (to 1e-9). */
static void report(void);
#define FUZZ_REPORT() report()
#include "fuzz_util.h"

#include "fsa/fsa.h"

static fsa_point_result res;
static fsa_polygon total;
static fsa_status st, st2;
static fsa_vehicle veh;

static void report(void)
{
    int i;
    fprintf(stderr, "eval_point %d total n %d dsm %g; eval_point_total %d n %d; planes n", (int)st,
            res.total.n, res.m.dsm_mps, (int)st2, total.n);
    for (i = 0; i < FSA_PLANES; ++i) {
        fprintf(stderr, " %d(%d hp)", res.plane[i].poly.n, res.plane[i].n_hp);
    }
    fprintf(stderr, "\nvehicle m %g L %g T %g a %g h %g I %g %g %g mu %g %g v %g\n", veh.mass_kg,
            veh.wheelbase_m, veh.track_m, veh.cg_behind_front_m, veh.cg_height_m, veh.ixx_kgm2,
            veh.iyy_kgm2, veh.izz_kgm2, veh.mu_x, veh.mu_y, veh.v_max_mps);
    for (i = 0; i < FSA_PLANES; ++i) {
        int k;
        for (k = 0; k < res.plane[i].poly.n; ++k) {
            fprintf(stderr, "  plane %d vertex (%g, %g)\n", i, res.plane[i].poly.u[k], res.plane[i].poly.x[k]);
        }
    }
}

static void check_margins(const fsa_margins *m, double vmax, int total)
{
    FUZZ_CHECK(isfinite(m->dsm_mps) && m->dsm_mps >= 0.0 && m->dsm_mps <= vmax * (1.0 + 1e-12));
    FUZZ_CHECK(isfinite(m->v_const_mps) && m->v_const_mps >= 0.0 &&
               m->v_const_mps <= vmax * (1.0 + 1e-12));
    /* +inf where only the sdd box bounds it (per plane and total, by
     * design: fsa.h), never NaN or negative. */
    FUZZ_CHECK(!isnan(m->ssm_mps2) && m->ssm_mps2 >= 0.0);
    (void)total;
    if (m->empty) {
        FUZZ_CHECK(m->dsm_mps == 0.0 && m->v_const_mps == 0.0 && m->ssm_mps2 == 0.0);
    }
}

static void check_poly(const fsa_polygon *p, double vmax, double box)
{
    int i;
    FUZZ_CHECK(p->n >= 0 && p->n <= FSA_POLY_MAX_VERTS);
    for (i = 0; i < p->n; ++i) {
        FUZZ_CHECK(isfinite(p->u[i]) && isfinite(p->x[i]));
        FUZZ_CHECK(p->x[i] >= -1e-6 && p->x[i] <= vmax * vmax * (1.0 + 1e-9) + 1e-6);
        FUZZ_CHECK(fabs(p->u[i]) <= box * (1.0 + 1e-9) + 1e-6);
    }
}

/* Two margins the same to 1e-9 (relative; equal infinities too). */
static int same(double a, double b)
{
    return a == b || fabs(a - b) <= 1e-9 * (1.0 + fabs(a) + fabs(b));
}

static void rot(fsa_mat3 *R, double yaw, double pitch, double roll)
{
    double cy = cos(yaw), sy = sin(yaw), cp = cos(pitch), sp = sin(pitch), cr = cos(roll),
           sr = sin(roll);
    R->m[0][0] = cy * cp;
    R->m[0][1] = cy * sp * sr - sy * cr;
    R->m[0][2] = cy * sp * cr + sy * sr;
    R->m[1][0] = sy * cp;
    R->m[1][1] = sy * sp * sr + cy * cr;
    R->m[1][2] = sy * sp * cr - cy * sr;
    R->m[2][0] = -sp;
    R->m[2][1] = cp * sr;
    R->m[2][2] = cp * cr;
}

static fsa_vec3 apply(const fsa_mat3 *R, double x, double y, double z)
{
    fsa_vec3 r;
    r.x = R->m[0][0] * x + R->m[0][1] * y + R->m[0][2] * z;
    r.y = R->m[1][0] * x + R->m[1][1] * y + R->m[1][2] * z;
    r.z = R->m[2][0] * x + R->m[2][1] * y + R->m[2][2] * z;
    return r;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_in f = fuzz_in_make(data, size);
    fsa_vehicle v = fsa_vehicle_default();
    fsa_options opt = fsa_options_default();
    fsa_path_point pt;
    double *fields[64];
    int i, w, dsm_plane, vehicle_ok, nfields;
    uint8_t sel = fuzz_u8(&f);
    double a, L, T, h;

    if (sel & 1) { /* a fuzzed vehicle */
        double *p = &v.mass_kg;
        for (i = 0; i < 11; ++i) {
            p[i] = fuzz_double(&f, p[i], 0.9 * p[i] + 0.1);
        }
    }
    if (sel & 2) {
        opt.sdd_box_mps2 = fuzz_double(&f, opt.sdd_box_mps2, opt.sdd_box_mps2);
    }
    vehicle_ok = fsa_vehicle_validate(&v) == FSA_OK && opt.sdd_box_mps2 > 0.0 &&
                 opt.sdd_box_mps2 <= FSA_SDD_BOX_MAX;

    memset(&pt, 0, sizeof pt);
    rot(&pt.pose.R, fuzz_double(&f, 0.0, 3.2), fuzz_double(&f, 0.0, 0.8),
        fuzz_double(&f, 0.0, 0.8));
    pt.x_m = fuzz_double(&f, 0.0, 50.0);
    pt.y_m = fuzz_double(&f, 0.0, 50.0);
    pt.psi_rad = fuzz_double(&f, 0.0, 3.2);
    pt.s_m = fuzz_double(&f, 10.0, 10.0);
    a = isfinite(v.cg_behind_front_m) ? v.cg_behind_front_m : 1.0;
    L = isfinite(v.wheelbase_m) ? v.wheelbase_m : 2.0;
    T = isfinite(v.track_m) ? v.track_m : 1.5;
    h = isfinite(v.cg_height_m) ? v.cg_height_m : 0.5;
    pt.pose.c.x = pt.x_m;
    pt.pose.c.y = pt.y_m;
    pt.pose.c.z = fuzz_double(&f, 0.0, 5.0);
    for (w = 0; w < FSA_WHEELS; ++w) {
        double bx = w == 0 ? a : a - L, by = w == 0 ? 0.0 : (w == 1 ? 0.5 * T : -0.5 * T);
        fsa_vec3 d = apply(&pt.pose.R, bx, by, -h), n;
        pt.pose.contact[w].x = pt.pose.c.x + d.x + fuzz_double(&f, 0.0, 0.05);
        pt.pose.contact[w].y = pt.pose.c.y + d.y + fuzz_double(&f, 0.0, 0.05);
        pt.pose.contact[w].z = pt.pose.c.z + d.z + fuzz_double(&f, 0.0, 0.05);
        n = apply(&pt.pose.R, fuzz_double(&f, 0.0, 0.3), fuzz_double(&f, 0.0, 0.3), 1.0);
        {
            double l = sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
            if (l > 0.0) {
                n.x /= l, n.y /= l, n.z /= l;
            }
        }
        pt.pose.normal[w] = n;
    }
    pt.t = apply(&pt.pose.R, 1.0, 0.0, 0.0);
    pt.k = apply(&pt.pose.R, 0.0, fuzz_double(&f, 0.0, 0.3), fuzz_double(&f, 0.0, 0.3));
    pt.w_s.x = fuzz_double(&f, 0.0, 0.3);
    pt.w_s.y = fuzz_double(&f, 0.0, 0.3);
    pt.w_s.z = fuzz_double(&f, 0.0, 0.3);
    pt.w_ss.x = fuzz_double(&f, 0.0, 0.3);
    pt.w_ss.y = fuzz_double(&f, 0.0, 0.3);
    pt.w_ss.z = fuzz_double(&f, 0.0, 0.3);
    pt.pose.iterations = 3;
    pt.status = FSA_OK;

    /* Then overwrite a few of the point's numbers with anything. */
    nfields = 0;
    fields[nfields++] = &pt.x_m;
    fields[nfields++] = &pt.y_m;
    fields[nfields++] = &pt.psi_rad;
    fields[nfields++] = &pt.s_m;
    for (i = 0; i < 9; ++i) {
        fields[nfields++] = &pt.pose.R.m[i / 3][i % 3];
    }
    fields[nfields++] = &pt.pose.c.x;
    fields[nfields++] = &pt.pose.c.y;
    fields[nfields++] = &pt.pose.c.z;
    for (w = 0; w < FSA_WHEELS; ++w) {
        fields[nfields++] = &pt.pose.contact[w].x;
        fields[nfields++] = &pt.pose.contact[w].y;
        fields[nfields++] = &pt.pose.contact[w].z;
        fields[nfields++] = &pt.pose.normal[w].x;
        fields[nfields++] = &pt.pose.normal[w].y;
        fields[nfields++] = &pt.pose.normal[w].z;
    }
    {
        fsa_vec3 *vs[4];
        vs[0] = &pt.t, vs[1] = &pt.k, vs[2] = &pt.w_s, vs[3] = &pt.w_ss;
        for (i = 0; i < 4; ++i) {
            fields[nfields++] = &vs[i]->x;
            fields[nfields++] = &vs[i]->y;
            fields[nfields++] = &vs[i]->z;
        }
    }
    while (fuzz_left(&f) >= 2) {
        uint8_t which = fuzz_u8(&f);
        if (which == 255) {
            break;
        }
        *fields[which % nfields] =
            (which & 0x80) ? fuzz_raw_double(&f) : fuzz_double(&f, *fields[which % nfields], 0.5);
    }

    veh = v;
    st = fsa_eval_point(&v, &pt, &opt, &res);
    st2 = fsa_eval_point_total(&v, &pt, &opt, &total, &dsm_plane);
    if (!vehicle_ok) {
        FUZZ_CHECK(st == FSA_E_ARG && st2 == FSA_E_ARG);
        return 0;
    }
    FUZZ_CHECK(st == FSA_OK || st == FSA_E_DEGENERATE || st == FSA_E_CAPACITY);
    FUZZ_CHECK(st2 == FSA_OK || st2 == FSA_E_DEGENERATE || st2 == FSA_E_CAPACITY);
    check_poly(&res.total, v.v_max_mps, opt.sdd_box_mps2);
    check_poly(&total, v.v_max_mps, opt.sdd_box_mps2);
    check_margins(&res.m, v.v_max_mps, 1);
    FUZZ_CHECK(res.m.empty == (res.total.n == 0));
    if (st != FSA_OK) {
        FUZZ_CHECK(res.m.empty && res.total.n == 0); /* never vouch for a failed point */
    }
    if (st2 != FSA_OK) {
        FUZZ_CHECK(total.n == 0);
    }
    for (i = 0; i < FSA_PLANES; ++i) {
        check_poly(&res.plane[i].poly, v.v_max_mps, opt.sdd_box_mps2);
        check_margins(&res.plane[i].m, v.v_max_mps, 0);
        FUZZ_CHECK(res.plane[i].m.empty == (res.plane[i].poly.n == 0));
        if (res.plane[i].status != FSA_OK) {
            FUZZ_CHECK(res.plane[i].poly.n == 0);
        }
    }
    FUZZ_CHECK(res.dsm_plane >= FSA_LIMIT_NONE && res.dsm_plane < FSA_PLANES);
    FUZZ_CHECK(res.ssm_plane >= FSA_LIMIT_NONE && res.ssm_plane < FSA_PLANES);
    /* The governor's fast path and the full evaluation decide emptiness by
     * one rule (a plane whose own FSA is empty empties the total, src/fsa.c)
     * and make the same polygon (the same half-planes clipped in the same
     * order): no tolerance for slivers (docs/reliability.md). */
    if (st == FSA_OK && st2 == FSA_OK) {
        FUZZ_CHECK((total.n == 0) == (res.total.n == 0));
        if (total.n > 0) {
            fsa_margins m2 = fsa_margins_of(&total, opt.sdd_box_mps2, 1);
            double scale = 1.0 + opt.sdd_box_mps2 + v.v_max_mps * v.v_max_mps;
            FUZZ_CHECK(total.n == res.total.n && dsm_plane == res.dsm_plane);
            FUZZ_CHECK(same(m2.dsm_mps, res.m.dsm_mps) && same(m2.ssm_mps2, res.m.ssm_mps2) &&
                       same(m2.v_const_mps, res.m.v_const_mps));
            for (i = 0; i < total.n; ++i) {
                FUZZ_CHECK(fabs(total.u[i] - res.total.u[i]) <= 1e-9 * scale &&
                           fabs(total.x[i] - res.total.x[i]) <= 1e-9 * scale);
            }
        }
    }
    return 0;
}
