# edmd/ owns event-driven hard-sphere dynamics (MODEL.md section 5) and its stages.
# It may call geometry/ only.
add_library(granpack_edmd STATIC event_driven.cpp stages.cpp)
target_link_libraries(granpack_edmd PUBLIC granpack_geometry)
# sqrt without the errno branch (results unchanged: sqrt stays correctly rounded). No
# -ffast-math: the collision roots must be exact.
target_compile_options(granpack_edmd PRIVATE -fno-math-errno)
