import { defineConfig } from 'vitest/config';

// Browser tests (npm run e2e): the built app served by `npm start` (e2e/globalSetup.ts), driven
// through the system Chromium. One file at a time: the machine is small and WebGL is software.
export default defineConfig({
  test: {
    include: ['e2e/**/*.e2e.ts'],
    globalSetup: ['e2e/globalSetup.ts'],
    testTimeout: 120_000,
    hookTimeout: 180_000,
    pool: 'forks',
    fileParallelism: false,
    maxWorkers: 1,
  },
});
