# embedder: the contrastive encoder, PCA and t-SNE, and the map of a round, as libraries
# testable without DDS; the embedder node wires them to DDS.
clrvis_library(clrvis_embedder
  SOURCES
    pca.cc
    tsne.cc
    tsne_kernel.cc
    tsne_grid.cc
    npy.cc
    conv.cc
    nt_xent.cc
    encoder.cc
    map_builder.cc
    map_quality.cc
    embedder_checkpoint.cc
    round_collector.cc
    embedder_config.cc
    embedder_loop.cc
  DEPS clrvis_core clrvis_nn clrvis_image Eigen3::Eigen ${OpenCV_LIBS})
# the large-map repulsion's FFT (tsne_grid.cc) is OpenCV's
target_include_directories(clrvis_embedder PRIVATE ${OpenCV_INCLUDE_DIRS})
# the repulsion loop is written for the compiler's vectoriser (omp simd, no OpenMP runtime)
set_source_files_properties(tsne_kernel.cc PROPERTIES
  COMPILE_OPTIONS "-O3;-ffast-math;-mrecip;-fopenmp-simd")

clrvis_test(embedder_test SOURCES embedder_checkpoint_test.cc tsne_test.cc tsne_grid_test.cc map_quality_test.cc pca_test.cc conv_test.cc round_collector_test.cc
  embedder_loop_test.cc map_builder_test.cc DEPS clrvis_embedder clrvis_nn)

# the node: LabelFrame, SampleRequest and RewardModelWeights in, StateMap out
clrvis_library(clrvis_embedder_node
  SOURCES embedder_node.cc
  DEPS clrvis_embedder clrvis_dds)
