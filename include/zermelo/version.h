/* The program's version, written into the files it makes (GPX creator, RTZ
 * author, synthetic forecasts' history) and printed by `zermelo --version`.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_VERSION_H
#define ZERMELO_VERSION_H

#define ZM_VERSION "0.1.0"

#endif
