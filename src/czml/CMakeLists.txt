# CZML export of a scene and the offline 3D viewer beside it (czml.hpp).
lnss_add_module(czml SOURCES czml.cpp viewer.cpp LINKS lnss::pipeline nlohmann_json::nlohmann_json)
