lnss_add_module(scene SOURCES scene.cpp LINKS lnss::frames PRIVATE_LINKS tomlplusplus::tomlplusplus)
