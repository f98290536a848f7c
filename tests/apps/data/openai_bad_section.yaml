vlm:
  openai:
    max_attempts: 0
