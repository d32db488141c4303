/* Pose on terrain: the three-contact fixed point of docs/model.md §Pose
 * (the paper's inverse kinematics, eqs. 6-10). With a wheel radius r > 0
 * (docs/model.md §Wheels) the same fixed point runs on the wheel centres
 * over the centre locus (fsa/wheel.h), the CG h - r above their plane;
 * the contacts written are the true ones, centre - r n. */
#include "fsa/pose.h"
#include "fsa/wheel.h"

#include <math.h>
#include <stddef.h>

/* Smallest n.z accepted: a contact plane steeper than ~89.4 deg is vertical
 * for our purposes (the vehicle cannot stand on it and R is ill-defined). */
#define MIN_NORMAL_Z 1e-2

/* What one solve keeps fixed: the heading, the body offsets of the wheel
 * centres (the contacts for r = 0), the wheel radius r and the CG's height
 * h - r above the centres' plane (computed once, not per iteration). */
typedef struct stance {
    double x_m, y_m, cos_psi, sin_psi, r_m, lift_m;
    fsa_vec3 body[FSA_WHEELS];
} stance;

static void stance_init(const fsa_vehicle *v, double x_m, double y_m, double psi_rad, stance *s)
{
    int w;
    s->x_m = x_m;
    s->y_m = y_m;
    s->cos_psi = cos(psi_rad);
    s->sin_psi = sin(psi_rad);
    s->r_m = v->wheel_radius_m;
    s->lift_m = v->cg_height_m - v->wheel_radius_m; /* h exactly for r = 0 */
    for (w = 0; w < FSA_WHEELS; ++w) {
        s->body[w] = fsa_vehicle_centre_body(v, w);
    }
}

/* The vehicle with its wheel centres on the plane through p0 with upward
 * normal n (any length): for r = 0 its contacts. The heading's slope and
 * the CG height use n unnormalised, so the square roots and divisions
 * overlap instead of chaining. */
static fsa_status place(const stance *s, fsa_vec3 p0, fsa_vec3 n, fsa_pose *out)
{
    double len = fsa_v3_norm(n), inv_nz = 1.0 / n.z;
    fsa_vec3 ex, ey;
    int w;
    if (!(n.z > MIN_NORMAL_Z * len) || !isfinite(len)) {
        return FSA_E_DEGENERATE;
    }
    /* e_x: in the contact plane and in the vertical plane of the heading,
     * so that its horizontal projection points along psi (paper eq. 10):
     * (cos, sin, -(cos n_x + sin n_y) / n_z) scaled by n_z > 0, so that
     * no division precedes its normalisation. */
    ex = fsa_v3_unit(
        fsa_v3(s->cos_psi * n.z, s->sin_psi * n.z, -(s->cos_psi * n.x + s->sin_psi * n.y)));
    /* CG at height h - r above the plane, straight above the ground track. */
    out->c = fsa_v3(s->x_m, s->y_m,
                    p0.z + (s->lift_m * len - (s->x_m - p0.x) * n.x - (s->y_m - p0.y) * n.y) * inv_nz);
    n = fsa_v3_scale(n, 1.0 / len);
    ey = fsa_v3_cross(n, ex);
    out->R = fsa_m3_from_cols(ex, ey, n);
    for (w = 0; w < FSA_WHEELS; ++w) {
        out->contact[w] = fsa_v3_add(out->c, fsa_m3_mul_v(&out->R, s->body[w]));
        out->normal[w] = n;
    }
    out->kinks = 0;
    return FSA_OK;
}

/* The wheel centres (out->contact) become the true contacts, centre - r n
 * (docs/model.md §Wheels); for r = 0 nothing changes. */
static void centres_to_contacts(const stance *s, fsa_pose *out)
{
    int w;
    for (w = 0; w < FSA_WHEELS && s->r_m > 0.0; ++w) {
        out->contact[w] = fsa_v3_sub(out->contact[w], fsa_v3_scale(out->normal[w], s->r_m));
    }
}

fsa_status fsa_pose_on_plane(const fsa_vehicle *v, fsa_vec3 p0, fsa_vec3 n, double x_m,
                             double y_m, double psi_rad, fsa_pose *out)
{
    stance s;
    fsa_status st;
    if (v == NULL || out == NULL || !isfinite(x_m) || !isfinite(y_m) || !isfinite(psi_rad)) {
        return FSA_E_ARG;
    }
    stance_init(v, x_m, y_m, psi_rad, &s);
    if (s.r_m > 0.0) {
        /* The centres' plane: the ground's, raised by r along its normal. */
        p0 = fsa_v3_add(p0, fsa_v3_scale(fsa_v3_unit(n), s.r_m));
    }
    st = place(&s, p0, n, out);
    if (st == FSA_OK) {
        centres_to_contacts(&s, out);
    }
    return st;
}

/* Terrain point under each contact's horizontal position; with nrm, the
 * terrain normals there too and, in slope, the gradients (dz/dx, dz/dy, 0)
 * they come from (the gradient costs a third more per query, so only an
 * iteration expected to be the last, or to allow a first-order step, asks
 * for it). The normals are fsa_terrain_height_normal_memo's. */
static fsa_status ground_points(const fsa_terrain *t, fsa_terrain_memo *memo, const fsa_pose *p,
                                fsa_vec3 g[FSA_WHEELS], fsa_vec3 *nrm, fsa_vec3 *slope)
{
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        double z, gx, gy, x = p->contact[w].x, y = p->contact[w].y;
        fsa_terrain_memo *m = memo != NULL ? &memo[w] : NULL;
        fsa_status st = fsa_terrain_height_memo(t, m, x, y, &z, nrm != NULL ? &gx : NULL,
                                                nrm != NULL ? &gy : NULL);
        if (st != FSA_OK) {
            return st;
        }
        g[w] = fsa_v3(p->contact[w].x, p->contact[w].y, z);
        if (nrm != NULL) {
            nrm[w] = fsa_v3_unit(fsa_v3(-gx, -gy, 1.0));
            slope[w] = fsa_v3(gx, gy, 0.0);
        }
    }
    return FSA_OK;
}

/* The centre locus under each wheel centre's horizontal position
 * (fsa_wheel_locus, r > 0): g the centres on it, nrm its normals (always:
 * the ascent has the gradient anyway); with kinks (not NULL), the kink
 * search too: bit w set where wheel w is within fsa_wheel_kink_reach of
 * a kink. */
static fsa_status centre_points(const fsa_terrain *t, const stance *s, const fsa_pose *p,
                                fsa_vec3 g[FSA_WHEELS], fsa_vec3 nrm[FSA_WHEELS],
                                fsa_vec3 near[FSA_WHEELS], int *kinks)
{
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_wheel_contact wc;
        /* near: the wheel's last contact (the solve's last iteration, or
         * the guess's), where the ascent mostly has a step or two left. */
        fsa_status st = fsa_wheel_locus_near(t, s->r_m, p->contact[w].x, p->contact[w].y,
                                             kinks != NULL, &near[w], &wc);
        if (st != FSA_OK) {
            return st;
        }
        near[w] = wc.contact;
        g[w] = fsa_v3(p->contact[w].x, p->contact[w].y, wc.z_m);
        nrm[w] = wc.normal;
        if (kinks != NULL && isfinite(wc.kink_m)) {
            *kinks |= 1 << w;
        }
    }
    return FSA_OK;
}

/* The kinks at the converged centres (out->contact), into out->kinks. */
static fsa_status find_kinks(const fsa_terrain *t, const stance *s, fsa_vec3 near[FSA_WHEELS],
                             fsa_pose *out)
{
    fsa_vec3 g[FSA_WHEELS], nrm[FSA_WHEELS];
    out->kinks = 0;
    return centre_points(t, s, out, g, nrm, near, &out->kinks);
}

/* The plane through the three ground points (F, RL, RR): (RL - F) x
 * (RR - F) points up. On failure out keeps the last iterate. */
static fsa_status place_on(const stance *s, const fsa_vec3 g[FSA_WHEELS], fsa_pose *out)
{
    return place(s, g[FSA_WHEEL_F],
                 fsa_v3_cross(fsa_v3_sub(g[FSA_WHEEL_RL], g[FSA_WHEEL_F]),
                              fsa_v3_sub(g[FSA_WHEEL_RR], g[FSA_WHEEL_F])),
                 out);
}

/* How far (m) a first-order step may carry a contact from the point of the
 * last query: its normal, taken there, then stands for the normal at
 * most this far (plus tol) from the final contact. */
static double nrm_reach(double tol_m)
{
    return 10.0 * tol_m;
}

/* The ground points under out's contacts to first order from the last
 * query's: g[w].z + slope . (contact - g[w]), where each contact moved at
 * most reach_m horizontally and that is provably within tol / 100 of the
 * interpolated height (fsa_terrain_memo_taylor: same bicubic piece,
 * Taylor's remainder bounded by the stencil's height range). Returns 0 if
 * any wheel's is not (then the terrain is queried). */
static int first_order_ground(const fsa_terrain *t, const fsa_terrain_memo *memo,
                              const fsa_pose *out, const fsa_vec3 slope[FSA_WHEELS],
                              double reach_m, double tol_m, fsa_vec3 g[FSA_WHEELS])
{
    fsa_vec3 g1[FSA_WHEELS];
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        double err, x = out->contact[w].x, y = out->contact[w].y;
        double dx = x - g[w].x, dy = y - g[w].y;
        if (!(dx * dx + dy * dy <= reach_m * reach_m) ||
            !fsa_terrain_memo_taylor(t, &memo[w], dx, dy, &err) || !(err <= 0.01 * tol_m)) {
            return 0;
        }
        g1[w] = fsa_v3(x, y, g[w].z + slope[w].x * dx + slope[w].y * dy);
    }
    for (w = 0; w < FSA_WHEELS; ++w) {
        g[w] = g1[w];
    }
    return 1;
}

/* Largest squared distance any contact moved. */
static double max_move2(const fsa_vec3 a[FSA_WHEELS], const fsa_vec3 b[FSA_WHEELS])
{
    double m = 0.0;
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_vec3 d = fsa_v3_sub(a[w], b[w]);
        double d2 = fsa_v3_dot(d, d);
        m = d2 > m ? d2 : m;
    }
    return m;
}

/* The first iterate: the guess's contact plane (through its front contact,
 * normal its e_z) carried to the new ground track, or, without a usable
 * guess, level ground at the terrain height under the CG. */
static fsa_status first_iterate(const fsa_terrain *t, const stance *s, const fsa_pose *guess,
                                fsa_pose *out)
{
    double z0;
    fsa_status st;
    if (guess != NULL) {
        fsa_vec3 p0 = guess->contact[FSA_WHEEL_F], n = fsa_m3_col(&guess->R, 2);
        if (s->r_m > 0.0) {
            p0 = fsa_v3_add(p0, fsa_v3_scale(n, s->r_m)); /* about the centres' plane */
        }
        if (isfinite(p0.x + p0.y + p0.z + n.x + n.y + n.z) && place(s, p0, n, out) == FSA_OK) {
            return FSA_OK;
        }
    }
    st = fsa_terrain_height(t, s->x_m, s->y_m, &z0, NULL, NULL);
    if (st != FSA_OK) {
        return st;
    }
    return place(s, fsa_v3(s->x_m, s->y_m, s->r_m > 0.0 ? z0 + s->r_m : z0),
                 fsa_v3(0.0, 0.0, 1.0), out);
}

/* The first iterate of a warm memo solve: guess's three contacts as they
 * are (fsa_pose_extrapolate's, along a path), so no placement is needed
 * for it; 0 (out untouched) if one is not finite. guess may be out. */
static int guess_contacts(const fsa_pose *guess, fsa_pose *out)
{
    int w;
    for (w = 0; w < FSA_WHEELS; ++w) {
        fsa_vec3 c = guess->contact[w];
        if (!isfinite(c.x + c.y + c.z)) {
            return 0;
        }
    }
    for (w = 0; w < FSA_WHEELS; ++w) {
        out->contact[w] = guess->contact[w];
    }
    return 1;
}

/* Whether the next iteration is expected to end the solve: in a
 * contracting fixed point successive moves shrink by a steady ratio, so
 * the next squared move is about m2 * (m2 / prev_m2). A wrong guess costs
 * time only: gradients not needed, or three normal queries after all. */
static int next_is_last(double m2, double prev_m2, double tol2)
{
    /* Squared ratio assumed before two moves are known: the contraction is
     * about (slope x CG height / wheelbase), 0.1 for a 0.3 slope. */
    const double prior = 0.01;
    double ratio = prev_m2 > 0.0 ? m2 / prev_m2 : prior;
    return ratio < 1.0 && m2 * ratio < tol2;
}

/* Normals at the converged contacts: those of the last height query when
 * it had them (its points lie within tol of the final contacts), else
 * three normal queries. */
static fsa_status final_normals(const fsa_terrain *t, fsa_terrain_memo *memo, const fsa_vec3 *nrm,
                                fsa_pose *out)
{
    fsa_status st = FSA_OK;
    int w;
    for (w = 0; w < FSA_WHEELS && st == FSA_OK; ++w) {
        if (nrm != NULL) {
            out->normal[w] = nrm[w];
        } else {
            st = fsa_terrain_height_normal_memo(t, memo != NULL ? &memo[w] : NULL, out->contact[w].x,
                                                out->contact[w].y, NULL, &out->normal[w]);
        }
    }
    return st;
}

fsa_status fsa_pose_solve_from(const fsa_terrain *t, const fsa_vehicle *v, double x_m,
                               double y_m, double psi_rad, double tol_m, const fsa_pose *guess,
                               fsa_pose *out)
{
    return fsa_pose_solve_memo(t, NULL, v, x_m, y_m, psi_rad, tol_m, guess, out);
}

fsa_status fsa_pose_solve_memo(const fsa_terrain *t, fsa_terrain_memo memo[FSA_WHEELS],
                               const fsa_vehicle *v, double x_m, double y_m, double psi_rad,
                               double tol_m, const fsa_pose *guess, fsa_pose *out)
{
    stance s;
    fsa_vec3 g[FSA_WHEELS], prev[FSA_WHEELS], nrm[FSA_WHEELS];
    /* One array for two uses that never meet (the small build's stack,
     * make cross): with r > 0 each wheel's last contact, the locus's hint
     * (near); with r = 0 the last query's gradients (slope), written by
     * ground_points before first_order_ground reads them. */
    fsa_vec3 aux[FSA_WHEELS];
    fsa_vec3 *const near = aux, *const slope = aux;
    double tol2 = tol_m * tol_m, m2 = 0.0;
    fsa_status st;
    /* grad: the next query asks for gradients. With a memo and a guess the
     * first does: a warm start mostly moves the contacts so little that
     * the second iteration can take its heights to first order from them.
     * have_nrm: nrm holds the normals of the last query; first_order: g
     * and slope hold that query's ground points and gradients, not yet
     * used for a first-order step. With wheels of radius r > 0 the
     * memos and first-order steps are not used (a locus query reads the
     * cells within r, not one stencil), and every query has gradients;
     * the kinks are searched once, at the converged centres. */
    int warm = memo != NULL && guess != NULL && v != NULL && !(v->wheel_radius_m > 0.0);
    int it, w, grad = warm, have_nrm = 0, first_order = 0;
    if (t == NULL || v == NULL || out == NULL || !(tol_m > 0.0) || !isfinite(x_m) ||
        !isfinite(y_m) || !isfinite(psi_rad)) {
        return FSA_E_ARG;
    }
    stance_init(v, x_m, y_m, psi_rad, &s);
    for (w = 0; w < FSA_WHEELS; ++w) { /* read before out (it may be guess) is written */
        near[w] = guess != NULL ? guess->contact[w] : fsa_v3(NAN, NAN, NAN);
    }
    if (warm && guess_contacts(guess, out)) {
        st = FSA_OK; /* the first iterate: guess's contacts as they are */
    } else {
        st = first_iterate(t, &s, guess, out); /* reads guess before out is written */
    }
    out->iterations = 0;
    for (it = 1; st == FSA_OK && it <= FSA_POSE_MAX_ITER; ++it) {
        double prev_m2;
        if (s.r_m > 0.0) {
            st = centre_points(t, &s, out, g, nrm, near, NULL);
            if (st != FSA_OK) {
                break;
            }
            have_nrm = 1;
        } else if (first_order &&
                   first_order_ground(t, memo, out, slope, nrm_reach(tol_m), tol_m, g)) {
            first_order = 0; /* once: the next iteration queries */
        } else {
            /* nrm and slope are written, not read, by ground_points. */
            // cppcheck-suppress legacyUninitvar
            st = ground_points(t, memo, out, g, grad ? nrm : NULL, slope);
            if (st != FSA_OK) {
                break;
            }
            have_nrm = grad;
            first_order = grad && warm;
        }
        for (w = 0; w < FSA_WHEELS; ++w) {
            prev[w] = out->contact[w];
        }
        st = place_on(&s, g, out);
        if (st != FSA_OK) {
            break;
        }
        out->iterations = it;
        prev_m2 = m2;
        m2 = max_move2(prev, out->contact);
        if (m2 < tol2) {
            st = final_normals(t, memo, have_nrm ? nrm : NULL, out);
            if (st == FSA_OK && s.r_m > 0.0) {
                st = find_kinks(t, &s, near, out);
                centres_to_contacts(&s, out);
            }
            return st;
        }
        grad = next_is_last(m2, prev_m2, tol2);
    }
    return st != FSA_OK ? st : FSA_E_NO_CONVERGENCE;
}

void fsa_pose_extrapolate(const fsa_pose *const prev[], int n, fsa_pose *out)
{
    /* Weights of the polynomial through n equally spaced values, evaluated
     * one step on (oldest first). */
    static const double weights[3][3] = {{1.0, 0.0, 0.0}, {-1.0, 2.0, 0.0}, {1.0, -3.0, 3.0}};
    fsa_vec3 p[FSA_WHEELS], nz = fsa_v3(0.0, 0.0, 0.0);
    int i, w;
    if (prev == NULL || out == NULL || n < 1) {
        return;
    }
    n = n > 3 ? 3 : n;
    /* What a guess is read for: its contact plane (front contact and
     * normal e_z: fsa_pose_solve_from) and its contacts (the memo solve). */
    for (w = 0; w < FSA_WHEELS; ++w) {
        p[w] = nz;
    }
    for (i = 0; i < n; ++i) {
        double k = weights[n - 1][i];
        for (w = 0; w < FSA_WHEELS; ++w) {
            p[w] = fsa_v3_add(p[w], fsa_v3_scale(prev[i]->contact[w], k));
        }
        nz = fsa_v3_add(nz, fsa_v3_scale(fsa_m3_col(&prev[i]->R, 2), k));
    }
    /* Only now is out written: it may be one of prev (pose.h). */
    for (w = 0; w < FSA_WHEELS; ++w) {
        out->contact[w] = p[w];
    }
    out->R.m[0][2] = nz.x;
    out->R.m[1][2] = nz.y;
    out->R.m[2][2] = nz.z;
}

fsa_status fsa_pose_solve(const fsa_terrain *t, const fsa_vehicle *v, double x_m, double y_m,
                          double psi_rad, double tol_m, fsa_pose *out)
{
    return fsa_pose_solve_from(t, v, x_m, y_m, psi_rad, tol_m, NULL, out);
}
