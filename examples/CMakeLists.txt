# Example programs (built by default; ADCC_BUILD_EXAMPLES=OFF skips them).
add_subdirectory(remote_planner)
