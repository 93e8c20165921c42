include(skin.cmake)
