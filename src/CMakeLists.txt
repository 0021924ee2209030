# Core physics. Each folder is one library; a folder is added once it has a
# CMakeLists.txt. RAILOPT_ONLY_DOMAINS (a list) restricts the build to some
# domains, for work on one domain while another is in progress.
set(RAILOPT_ONLY_DOMAINS "" CACHE STRING "Build only these core domains (empty: all)")
set(RAILOPT_DOMAINS core model analytic ode pneumatic track ride vehicle signal)
railopt_add_domains(${RAILOPT_DOMAINS})
