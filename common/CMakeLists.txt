# What two or more roles share. One folder a concept; each builds one static library.
add_subdirectory(util)
add_subdirectory(rng)
add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(env)
add_subdirectory(nn)
add_subdirectory(episode)
add_subdirectory(io)
