# Core physics. Each folder is one library; a folder is added once it has a
# CMakeLists.txt. RAILOPT_ONLY_DOMAINS (a list) restricts the build to some
# domains, for work on one domain while another is in progress.
set(RAILOPT_ONLY_DOMAINS "" CACHE STRING "Build only these core domains (empty: all)")
# In dependency order, tier by tier (docs/architecture.md; checked by
# tests/layering_test.sh): a library links and includes only libraries of a
# lower tier.
set(RAILOPT_DOMAINS
    core                           # tier 0
    model ode ride track           # tier 1
    analytic pneumatic signal      # tier 2
    vehicle)                       # tier 3
railopt_add_domains(${RAILOPT_DOMAINS})
