/* Status names (see fsa/status.h). */
#include "fsa/status.h"

const char *fsa_status_str(fsa_status st)
{
    switch (st) {
    case FSA_OK: return "ok";
    case FSA_E_ARG: return "invalid argument";
    case FSA_E_CAPACITY: return "capacity exceeded";
    case FSA_E_UNKNOWN_TERRAIN: return "unknown terrain";
    case FSA_E_NO_CONVERGENCE: return "pose solve did not converge";
    case FSA_E_DEGENERATE: return "degenerate geometry";
    case FSA_E_NO_NEIGHBOUR: return "neighbour point without pose";
    case FSA_E_ABI: return "caller built with other FSA_* sizes than the library (config.h)";
    case FSA_E_LATTICE: return "tile off the map's lattice";
    case FSA_E_VEH_MASS: return "mass must be finite and > 0";
    case FSA_E_VEH_GEOMETRY:
        return "wheelbase, track and CG height must be finite and > 0, wheel radius in [0, CG height)";
    case FSA_E_VEH_CG: return "CG must lie strictly between the front and rear axles";
    case FSA_E_VEH_INERTIA: return "inertias must be finite and > 0";
    case FSA_E_VEH_FRICTION: return "friction coefficients must be finite and >= 0";
    case FSA_E_VEH_SPEED: return "v_max must be finite and > 0";
    case FSA_E_VEH_MODEL:
        return "model must be quasi3d (tricycle contacts) or exact3d with 3..8 friction sides";
    case FSA_E_VEH_RESERVE: return "load reserve must be in [0, 0.5]";
    case FSA_E_CRC: return "crc mismatch";
    case FSA_E_COUNTER: return "counter 15 (never sent)";
    case FSA_E_CONTENT: return "inconsistent contents";
    case FSA_E_DLC: return "DLC is not 8";
    }
    return "unknown status";
}
