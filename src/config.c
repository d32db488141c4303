/* The build signature (see fsa/config.h): what the library was compiled
 * with, for the init functions to compare with their caller's. */
#include "fsa/config.h"

uint32_t fsa_build_signature(void)
{
    return FSA_BUILD_SIGNATURE;
}

fsa_status fsa_build_check(uint32_t signature)
{
    return signature == FSA_BUILD_SIGNATURE ? FSA_OK : FSA_E_ABI;
}
