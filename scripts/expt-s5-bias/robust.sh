cd /work/wt/s5-bias
for e in 22 0 3 7; do
  FSA_EXPT=$e FSA_TAU=4 FSA_SCENES=48 FSA_SEED=424242 FSA_REPO=$PWD FSA_BUILD=$PWD/build/rel build/rel/tests/test_surface > /tmp/s5b/rob_$e.log 2>&1
  echo "$e $(grep -c FAILS /tmp/s5b/rob_$e.log)" >> /tmp/s5b/rob_summary.txt
done
