# Modules, lowest first; each links only to modules above it in this list
# (core <- time <- frames <- ephem <- gnss <- scene).
add_subdirectory(core)
add_subdirectory(time)
add_subdirectory(frames)
add_subdirectory(ephem)
add_subdirectory(gnss)
add_subdirectory(scene)
