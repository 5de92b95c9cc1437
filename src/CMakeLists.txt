# Modules, lowest first; each links only downward:
#   core <- time <- frames <- ephem <- orbit <- scene, frames <- gnss <- link; gnss <- timing;
#   ephem <- relativity <- gnss, visibility; gnss, ephem, link, timing, orbit, shapes <- visibility;
#   orbit, timing <- navigation; core <- coverage;
#   all <- pipeline <- study <- cli; pipeline <- czml <- cli
add_subdirectory(core)
add_subdirectory(time)
add_subdirectory(frames)
add_subdirectory(ephem)
add_subdirectory(relativity)
add_subdirectory(gnss)
add_subdirectory(link)
add_subdirectory(orbit)
add_subdirectory(scene)
add_subdirectory(timing)
add_subdirectory(visibility)
add_subdirectory(navigation)
add_subdirectory(coverage)
add_subdirectory(pipeline)
add_subdirectory(study)
add_subdirectory(czml)
