# Packaging, included at the end of the top-level CMakeLists.txt: what an install holds besides
# the programs, configs and pictures of the top-level file (the operator's web page, the
# documentation), and the Debian package CPack builds from it (scripts/package):
# npr-wall_<version>_<arch>.deb, installing under /usr, with systemd units, the conffile
# /etc/npr-wall/wall.json and the system user npr (the files in deploy/debian/).
#
# The units and the conffile are the install component `debian`, which a plain
# `cmake --install` leaves out (EXCLUDE_FROM_ALL): an install into /opt/npr-wall
# (docs/DEPLOY.md) must not write /etc or /lib/systemd. CPack installs every other component
# and then that one (CPACK_INSTALL_CMAKE_PROJECTS below).

set(NPR_DEBIAN_DIR ${PROJECT_SOURCE_DIR}/deploy/debian)

# The operator's page: share/npr-wall/web/index.html and the rest.
if(EXISTS ${PROJECT_SOURCE_DIR}/web/operator)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/operator/ DESTINATION share/npr-wall/web)
else()
  message(WARNING "web/operator/ is missing: installs and packages will have no operator page")
endif()

# The documentation, its tree kept so that the links work (README.md shows docs/images/...,
# the pages in docs/ show images/...); the licence as Debian's copyright file.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/npr-wall)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION share/doc/npr-wall RENAME copyright)
file(GLOB NPR_DOC_PAGES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${NPR_DOC_PAGES} DESTINATION share/doc/npr-wall/docs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/images DESTINATION share/doc/npr-wall/docs)

# Only in the package: the installed config (a 2x2 wall on this machine, state in
# /var/lib/npr-wall) and the units, at Debian 12's places for a package's units.
install(FILES ${NPR_DEBIAN_DIR}/wall.json DESTINATION /etc/npr-wall
        COMPONENT debian EXCLUDE_FROM_ALL)
install(FILES ${NPR_DEBIAN_DIR}/npr-wall.service ${NPR_DEBIAN_DIR}/npr-master.service
        DESTINATION /lib/systemd/system COMPONENT debian EXCLUDE_FROM_ALL)
install(FILES ${NPR_DEBIAN_DIR}/npr-render-node@.service DESTINATION /lib/systemd/user
        COMPONENT debian EXCLUDE_FROM_ALL)

# CPack: one Debian package of everything (no per-component packages).
set(CPACK_GENERATOR DEB)
set(CPACK_VERBATIM_VARIABLES ON)
set(CPACK_MONOLITHIC_INSTALL ON)
set(CPACK_INSTALL_CMAKE_PROJECTS
    "${CMAKE_BINARY_DIR};npr_wall;ALL;/"     # every component but those EXCLUDE_FROM_ALL
    "${CMAKE_BINARY_DIR};npr_wall;debian;/") # and the package's own files
set(CPACK_PACKAGE_NAME npr-wall)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The NPR wall developers")
set(NPR_PACKAGE_MAINTAINER "The NPR wall developers <npr-wall@invalid>"
    CACHE STRING "Maintainer field of the Debian package (Name <address>)")
set(CPACK_PACKAGE_CONTACT ${NPR_PACKAGE_MAINTAINER})
set(CPACK_DEBIAN_PACKAGE_MAINTAINER ${NPR_PACKAGE_MAINTAINER})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "interactive non-photorealistic canvas for tiled projector walls")
# The long description, in lines of Debian's width (CPack indents them).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "The NPR wall is an interactive non-photorealistic painting canvas for tiled
projector walls and touch tables, after Schwarz, Isenberg, Mason and
Carpendale (NPAR 2007). Artists paint with rendering primitives
(brush-stroke textures, pointillist dots, mosaic tiles, image primitives)
that stay alive on the canvas and follow the interaction buffers their tools
paint into. npr-master steps the canvas and broadcasts its changes over
ZeroMQ, one npr-render-node per projector draws its blended tile in
lock-step, npr-wall runs a whole wall on one machine, npr-calibrate imports,
captures and previews projector calibrations (MPCDI) and npr-input shows
what a touch frame reports. The package installs the programs, the example
configs, sessions and pictures, a 2x2 wall on one machine as
/etc/npr-wall/wall.json, the operator's web page, the documentation and
systemd units for npr-wall, npr-master and npr-render-node@ (a user unit).")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # npr-wall_<version>_<arch>.deb
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# Depends: the shared libraries' packages (dpkg-shlibdeps; a build with NPR_SANITIZE=ON adds
# the sanitizers' runtimes), and what is needed at run time without being linked: the
# interface's font, Mesa's EGL and llvmpipe (no GPU), adduser for the postinst. ip (--netns)
# is only recommended.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser, fonts-dejavu-core, libegl-mesa0, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "iproute2")

# Control files: CPack marks nothing under /etc as a conffile by itself, so the list is
# written here; the maintainer scripts make and remove the npr user and /var/lib/npr-wall.
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/debian/conffiles CONTENT "/etc/npr-wall/wall.json\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/debian/conffiles
    ${NPR_DEBIAN_DIR}/postinst
    ${NPR_DEBIAN_DIR}/prerm
    ${NPR_DEBIAN_DIR}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON) # scripts 0755, conffiles 0644

include(CPack)
