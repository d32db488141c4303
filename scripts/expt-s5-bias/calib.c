#include "support.h"
#include <stdlib.h>
#include "fsa/fsa.h"
#include "fsa/surface.h"
#define NX 160
static fsa_cell cells[NX*NX]; static fsa_surface_node nodes[NX*NX];
static double work[FSA_SURFACE_WORK_DOUBLES(NX, 16)];
static double gauss(uint64_t *s){double u1=test_uniform(s),u2=test_uniform(s);return sqrt(-2*log(u1>1e-300?u1:1e-300))*cos(2*M_PI*u2);}
int main(int argc,char**argv){
  fsa_surface_bank b; fsa_terrain t; uint64_t s=7; int i,j; double taus[]={2,2.5,3,3.5,4,5};int k;
  fsa_surface_bank_init(&b,0.05,3.0);
  fsa_terrain_init(&t,cells,NX*NX,NX,NX,0.05,0,0);
  for(j=0;j<NX;j++)for(i=0;i<NX;i++)fsa_terrain_set(&t,i,j,0.3*(i*0.05)*(i*0.05)*0.5+0.02*gauss(&s));
  for(k=0;k<6;k++){ fsa_expt=atoi(argv[1]); fsa_expt_tau=taus[k]; fsa_expt_tau2=taus[k]+1.5; fsa_expt_tau3=taus[k]+1.0; fsa_expt_fired=0;
    fsa_surface_estimate(&t,&b,0.02,32,NX-33,32,NX-33,nodes,work,sizeof work/sizeof work[0]);
    printf("tau %.1f tau2 %.1f fired %ld of %d nodes (%.2f %%)\n",taus[k],fsa_expt_tau2,fsa_expt_fired,(NX-64)*(NX-64),100.0*fsa_expt_fired/((NX-64)*(NX-64)));}
  return 0;}
