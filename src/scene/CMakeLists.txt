lnss_add_module(scene SOURCES scene.cpp LINKS lnss::frames lnss::link PRIVATE_LINKS tomlplusplus::tomlplusplus)
