// A deliberate data race in an OpenMP loop. scripts/test.sh --tsan builds it
// with the TSan build's compiler, flags and runtime options and requires
// ThreadSanitizer to report it: a TSan setup that would miss races (Archer not
// loaded, libomp's internals hiding real races) fails CI instead of passing.
#include <cstdio>

int main() {
  long sum = 0;
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 100000; ++i) sum += i;  // unsynchronized: the race
  std::printf("%ld\n", sum);
  return 0;
}
