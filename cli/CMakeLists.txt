add_executable(lnss main.cpp commands.cpp visibility_command.cpp filter.cpp study_command.cpp render_command.cpp
                    proper_time_command.cpp navigate_command.cpp coverage_command.cpp
                    export_command.cpp)
target_link_libraries(lnss PRIVATE lnss::pipeline lnss::study lnss::czml lnss::render MPI::MPI_CXX CLI11::CLI11)
target_compile_definitions(lnss PRIVATE LNSS_VERSION="${PROJECT_VERSION}" LNSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(lnss PRIVATE ${LNSS_WARNINGS})
