add_executable(lnss main.cpp commands.cpp output.cpp visibility_command.cpp render_command.cpp)
target_link_libraries(lnss PRIVATE lnss::context lnss::visibility lnss::render CLI11::CLI11)
target_compile_definitions(lnss PRIVATE LNSS_VERSION="${PROJECT_VERSION}")
target_compile_options(lnss PRIVATE ${LNSS_WARNINGS})
