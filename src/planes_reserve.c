/* The load reserve folded into a plane's problem, once per build
 * (see fsa/internal/planes_reserve.h; docs/model.md §Load reserve). */
#include "fsa/internal/planes_reserve.h"

fsa_status fsa_plane_build_reserved(const fsa_vehicle *v, const fsa_path_point *pt,
                                    fsa_plane_id id, fsa_plane_problem *out)
{
    fsa_plane_contact *c = out->contact;
    fsa_status st = fsa_plane_build_plain(v, pt, id, out);
    double r0, r1;
    if (st != FSA_OK) {
        return st;
    }
    /* Each contact keeps R_i, the plane's own static share of m g0 on
     * level ground: roll and yaw half each (the roll plane's rear wheels
     * carry the whole weight, the yaw plane's axles m g_k / 2 each),
     * pitch b/L front and a/L rear. */
    if (id == FSA_PLANE_PITCH) {
        r0 = fsa_vehicle_reserve_n(v, fsa_vehicle_static_share(v, FSA_WHEELS, FSA_WHEEL_F));
        r1 = 2.0 * fsa_vehicle_reserve_n(v, fsa_vehicle_static_share(v, FSA_WHEELS, FSA_WHEEL_RL));
    } else {
        r0 = r1 = fsa_vehicle_reserve_n(v, 0.5);
    }
    if (out->friction == FSA_FRICTION_BOX) {
        /* The reserve carries no friction: off the boxes' loads (at least 0). */
        c[0].load_n = c[0].load_n > r0 ? c[0].load_n - r0 : 0.0;
        c[1].load_n = c[1].load_n > r1 ? c[1].load_n - r1 : 0.0;
    } else {
        /* phi = phi_R + phi' with phi_R = R_i on each contact's d1, so
         * E phi' = U sdd + V x + Q - E phi_R: E phi_R, the d1 columns
         * weighted, is what the reduction takes off Q. */
        out->q_reserve = fsa_v3_add(fsa_v3_scale(fsa_plane_e_column(&c[0], c[0].d1), r0),
                                    fsa_v3_scale(fsa_plane_e_column(&c[1], c[1].d1), r1));
    }
    return FSA_OK;
}
