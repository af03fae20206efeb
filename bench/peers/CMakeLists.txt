# Peer libraries, only for comparison benchmarks (never linked into sitenav itself).
# Boost Graph Library: A* on the same 8-connected, no-corner-cutting grid as RouteSearch.
find_package(Boost 1.70 REQUIRED)
add_executable(bench_route_bgl bench_route_bgl.cpp)
target_link_libraries(bench_route_bgl PRIVATE sitenav sitenav_io Boost::boost benchmark::benchmark)
target_compile_definitions(bench_route_bgl PRIVATE SITENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---- peers helper: sitenav vs OMPL (RRT*, BIT*, RRTConnect) on shared problem sets --------------
# peer_compare runs every planner on every problem and logs one CSV row per run
# (scripts/bench-peers.sh, summarised by scripts/summarize_peers.py into docs/benchmarks/peers.md).
# Debian's omplConfig.cmake sets OMPL_INCLUDE_DIRS / OMPL_LIBRARIES (no imported target).
find_package(ompl QUIET)
if(OMPL_FOUND)
  # Debian's config also lists libboost_filesystem.so / libboost_system.so, whose -dev packages
  # libompl-dev does not pull in; libompl.so already links them, so keep only what exists.
  set(PEERS_OMPL_LIBS "")
  foreach(lib ${OMPL_LIBRARIES})
    if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
      list(APPEND PEERS_OMPL_LIBS "${lib}")
    endif()
  endforeach()
  add_executable(peer_compare ${CMAKE_CURRENT_SOURCE_DIR}/peer_compare.cpp)
  target_include_directories(peer_compare SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_include_directories(peer_compare PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(peer_compare PRIVATE sitenav sitenav_io ${PEERS_OMPL_LIBS})
  target_compile_definitions(peer_compare PRIVATE SITENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(WARNING "OMPL not found: bench/peers/peer_compare is not built (scripts/install-deps.sh --bench)")
endif()
# ---- end peers helper ----------------------------------------------------------------------------

# ---- reeds_shepp helper: sitenav's Reeds-Shepp lengths vs OMPL's ReedsSheppStateSpace ----------
if(OMPL_FOUND)
  add_executable(rs_vs_ompl ${CMAKE_CURRENT_SOURCE_DIR}/rs_vs_ompl.cpp)
  target_include_directories(rs_vs_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(rs_vs_ompl PRIVATE sitenav ${PEERS_OMPL_LIBS})
endif()
