/* EXPT diagnostic (not committed): test_surface's random bump scenes. */
#include "support.h"
#include <stdlib.h>
#include <string.h>
#include "fsa/fsa.h"
#include "fsa/surface.h"
#include "fsa/path.h"
#define CELL 0.05
#define SN_X 200
#define SN_Y 120
static fsa_cell scene_cells[SN_X * SN_Y];
static fsa_surface_node scene_nodes[SN_X * SN_Y];
static double scene_work[FSA_SURFACE_WORK_DOUBLES(SN_X, 16)];
static double hill_a[4], hill_x[4], hill_y[4], hill_s[4];
static fsa_surface_bank bank;
static double gauss(uint64_t *s)
{
    double u1 = test_uniform(s), u2 = test_uniform(s);
    return sqrt(-2.0 * log(u1 > 1e-300 ? u1 : 1e-300)) * cos(2.0 * M_PI * u2);
}
static double hills(double x, double y)
{
    double z = 0.0; int k;
    for (k = 0; k < 4; ++k) { double dx = x - hill_x[k], dy = y - hill_y[k];
        z += hill_a[k] * exp(-(dx * dx + dy * dy) / (2.0 * hill_s[k] * hill_s[k])); }
    return z;
}
static double hills_xx(double x, double y)
{
    double z = 0.0; int k;
    for (k = 0; k < 4; ++k) { double dx = x - hill_x[k], dy = y - hill_y[k], s2 = hill_s[k]*hill_s[k];
        z += hill_a[k] * exp(-(dx * dx + dy * dy) / (2.0 * s2)) * (dx*dx/(s2*s2) - 1.0/s2); }
    return z;
}
static fsa_path_point p0[128], p1[128];
static fsa_point_result r;
static int path(const fsa_terrain *t, const fsa_vehicle *v, fsa_path_point *pts)
{
    fsa_spline sp; fsa_spline_knot knots[2]; const double xy[4] = {-2.5, 0.0, 2.5, 0.0}; int n;
    fsa_spline_fit(&sp, knots, 2, xy, 2); fsa_path_sample(&sp, 0.05, pts, 128, &n);
    fsa_path_solve_poses(t, v, pts, n, NULL); fsa_path_differentiate(pts, n); return n;
}
static void evalp(const fsa_terrain *t, const fsa_vehicle *v, fsa_path_point *pt, double k, double *dsm, double *vc, fsa_geom_bounds *gb)
{
    fsa_options o = fsa_options_default();
    if (pt->status != FSA_OK) { *dsm = *vc = NAN; return; }
    if (t->fit) fsa_surface_bounds(t, v, pt, k, &o.bounds);
    if (gb) *gb = o.bounds;
    fsa_eval_point(v, pt, &o, &r); *dsm = r.m.dsm_mps; *vc = r.m.v_const_mps;
}
static double est_curv(const fsa_terrain *t, double x, double y)
{
    double h = 1e-3, g1, g2;
    fsa_surface_height(t, x + h, y, NULL, &g1, NULL);
    fsa_surface_height(t, x - h, y, NULL, &g2, NULL);
    return (g1 - g2) / (2 * h);
}
static void node_info(const fsa_terrain *t, double x, double y)
{
    int i = (int)lround((x + 5.0) / CELL), j = (int)lround((y + 3.0) / CELL);
    const fsa_surface_node *n = &scene_nodes[fsa_terrain_index(t, i, j)];
    const fsa_surface_kernel *k = &bank.k[n->kernel];
    printf("      node(%d,%d) kern %d (rx %d ry %d) reach %d hxx %.3f se %.3f bias %.3f | true %.3f\n", i, j, n->kernel, k->rx, k->ry, n->reach,
           n->p[FSA_SF_HXX], n->se[FSA_SF_HXX], n->bias[FSA_SF_HXX], hills_xx(-5.0 + i * CELL, -3.0 + j * CELL));
}
int main(int argc, char **argv)
{
    fsa_vehicle v = fsa_vehicle_default();
    uint64_t s = getenv("FSA_SEED") ? (uint64_t)atoll(getenv("FSA_SEED")) : 99; int scene, want = argc > 1 ? atoi(argv[1]) : 3; if (getenv("FSA_TAU")) fsa_expt_tau = atof(getenv("FSA_TAU"));
    fsa_expt = argc > 2 ? atoi(argv[2]) : 3; { extern int fsa_expt_dbg_i, fsa_expt_dbg_j; if (argc > 5) { fsa_expt_dbg_i = atoi(argv[4]); fsa_expt_dbg_j = atoi(argv[5]); } }
    fsa_surface_bank_init(&bank, CELL, FSA_SURFACE_GAMMA_DEFAULT);
    for (scene = 0; scene <= want; ++scene) {
        fsa_terrain t; int32_t i, j, k, n; uint64_t ns = 5000u + (uint64_t)scene;
        for (k = 0; k < 4; ++k) {
            hill_a[k] = 0.6 * (test_uniform(&s) - 0.5); hill_x[k] = 4.0 * (test_uniform(&s) - 0.5);
            hill_y[k] = 1.5 * (test_uniform(&s) - 0.5);
            hill_s[k] = k == 0 ? 0.15 + 0.1 * test_uniform(&s) : 0.6 + 1.0 * test_uniform(&s);
        }
        hill_a[0] = (hill_a[0] < 0.0 ? -1.0 : 1.0) * (0.05 + 0.05 * test_uniform(&s));
        fsa_terrain_init(&t, scene_cells, SN_X * SN_Y, SN_X, SN_Y, CELL, -5.0, -3.0);
        for (j = 0; j < SN_Y; ++j) for (i = 0; i < SN_X; ++i) fsa_terrain_set(&t, i, j, hills(-5.0 + i * CELL, -3.0 + j * CELL));
        if (scene < want) { for (j = 0; j < SN_Y; ++j) for (i = 0; i < SN_X; ++i) (void)gauss(&ns); continue; }
        n = path(&t, &v, p0);
        for (j = 0; j < SN_Y; ++j) for (i = 0; i < SN_X; ++i)
            fsa_terrain_set(&t, i, j, hills(-5.0 + i * CELL, -3.0 + j * CELL) + (getenv("FSA_NONOISE") ? 0.0 * gauss(&ns) : 0.02 * gauss(&ns)));
        fsa_surface_estimate(&t, &bank, 0.02, 0, SN_X - 1, 0, SN_Y - 1, scene_nodes, scene_work, sizeof scene_work / sizeof scene_work[0]);
        printf("scene %d sharp: a %.3f x %.3f y %.3f s %.3f; others:", scene, hill_a[0], hill_x[0], hill_y[0], hill_s[0]);
        for (k = 1; k < 4; ++k) printf(" (%.2f %.2f %.2f %.2f)", hill_a[k], hill_x[k], hill_y[k], hill_s[k]);
        printf("\n");
        fsa_surface_attach(&t, scene_nodes);
        path(&t, &v, p1);
        {
            double d0[128], c0[128], d1[128], c1[128], dk0[128], ck0[128];
            int m0 = -1, m1 = -1;
            fsa_terrain t0 = t; t0.fit = NULL; (void)t0;
            for (i = 0; i < n; ++i) {
                fsa_terrain tn = t; tn.fit = NULL;
                evalp(&tn, &v, &p0[i], 0, &d0[i], &c0[i], NULL);
                evalp(&t, &v, &p1[i], 2.0, &d1[i], &c1[i], NULL);
                evalp(&t, &v, &p1[i], 0.0, &dk0[i], &ck0[i], NULL);
                if (m0 < 0 || d0[i] < d0[m0]) m0 = i;
                if (m1 < 0 || d1[i] < d1[m1]) m1 = i;
            }
            printf("min DSM0 %.3f at x %.2f; min DSM1 %.3f at x %.2f\n", d0[m0], p0[m0].x_m, d1[m1], p1[m1].x_m);
            for (i = 0; i < n; ++i) {
                fsa_geom_bounds gb; double dd, cc;
                if (fabs(p0[i].x_m - p0[m0].x_m) > 0.8 && fabs(p0[i].x_m - p1[m1].x_m) > 0.3) continue;
                evalp(&t, &v, &p1[i], 2.0, &dd, &cc, &gb);
                {
                    const fsa_mat3 *R0 = &p0[i].pose.R, *R1 = &p1[i].pose.R; double kb0[3], kb1[3]; int a;
                    for (a = 0; a < 3; ++a) { kb0[a] = R0->m[0][a]*p0[i].k.x + R0->m[1][a]*p0[i].k.y + R0->m[2][a]*p0[i].k.z;
                                              kb1[a] = R1->m[0][a]*p1[i].k.x + R1->m[1][a]*p1[i].k.y + R1->m[2][a]*p1[i].k.z; }
                    printf("x %5.2f DSM %.3f -> %.3f (k0 %.3f) vc %.3f -> %.3f%s | kz %.3f est %.3f box %.3f | kx %.3f est %.3f box %.3f | Wp %.3f est %.3f box %.3f | Wr %.3f est %.3f box %.3f | tilt box %.4f\n",
                       p0[i].x_m, d0[i], d1[i], dk0[i], c0[i], c1[i], d1[i] > d0[i] ? " OPT" : "",
                       kb0[2], kb1[2], gb.k_axis[2], kb0[0], kb1[0], gb.k_axis[0],
                       p0[i].w_ss.y, p1[i].w_ss.y, gb.w_ss[1], p0[i].w_ss.x, p1[i].w_ss.x, gb.w_ss[0], gb.tilt_rad);
                }
                if (argc > 3 || i == m1 || i == m0) {
                    int w;
                    for (w = 0; w < FSA_WHEELS; ++w) {
                        double x = p1[i].pose.contact[w].x, y = p1[i].pose.contact[w].y, se, bc;
                        fsa_surface_se(&t, x, y, 1, 0, NULL, NULL, &se, NULL, &bc);
                        printf("   wheel %d at (%.3f %.3f): true hxx %.3f est %.3f se %.3f biasallow %.3f\n", w, x, y, hills_xx(x, y), est_curv(&t, x, y), se, bc);
                        node_info(&t, x, y);
                    }
                }
            }
        }
        break;
    }
    return 0;
}
