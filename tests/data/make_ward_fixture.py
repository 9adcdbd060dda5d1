#!/usr/bin/python3
"""Regenerates the Ward clustering fixture of labeler/ward_test.cc with Debian's scipy and
scikit-learn (python3-sklearn 1.2.1): 300 2-D points (blobs and uniform noise), scipy's Ward
merge heights, and sklearn's AgglomerativeClustering(linkage="ward") labels for 12 clusters.
Run from this directory: ./make_ward_fixture.py"""
import numpy as np
from scipy.cluster.hierarchy import ward
from sklearn.cluster import AgglomerativeClustering

rng = np.random.default_rng(2026)
centres = rng.uniform(-30, 30, (8, 2))
points = np.vstack([c + rng.normal(0, 2.5, (30, 2)) for c in centres] +
                   [rng.uniform(-35, 35, (60, 2))])
points = np.round(points, 6)  # what the CSV holds is what both sides cluster
np.savetxt("ward_points.csv", points, delimiter=",", fmt="%.6f")
np.savetxt("ward_heights.csv", ward(points)[:, 2], fmt="%.12g")
labels = AgglomerativeClustering(n_clusters=12, linkage="ward").fit_predict(points)
np.savetxt("ward_labels_12.csv", labels, fmt="%d")
